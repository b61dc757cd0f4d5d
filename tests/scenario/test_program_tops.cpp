// Every program's top, as a user meets it: a bad command line exits with the
// documented status 2 (not CLI11's own numbers) and --help with 0; an error
// nothing below main caught ends the program with its name, what went wrong
// and a documented status, never a signal (docs/PROTOCOL.md, "Exit statuses").
#include "scenario.hpp"

#include "exit_status.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
using namespace std::chrono_literals;

namespace {

int exit_status(const Scene& s, const std::vector<std::string>& args) {
    Process p(args, s.log());
    return p.wait_for(60s);
}

struct BadLines {
    std::string program;
    std::vector<std::vector<std::string>> lines;  // each exits kExitUsage
};

}  // namespace

TEST(ProgramTop, EveryBadCommandLineExitsTwoAndHelpExitsZero) {
    Scene s;
    const std::string world = troupe::test::kEnv1;
    std::vector<BadLines> programs{
        {"troupe-server",
         {{"--no-such-option"}, {world, "--seed"}, {world, "--deadline-ms", "-5"}, {world, "--seed", "x"}}},
        {"troupe-robot",
         {{"--no-such-option"}, {"--robot", "r", "--lcm-url"}, {"--robot", "r", "--algorithm", "timer", "--data-lane", "9999"},
          {"--robot", "r", "--algorithm", "no-such-algorithm"}}},
        {"troupe-run",
         {{"--no-such-option"}, {"trial", "--algorithm", "timer", "--seed", "1"}, {"experiment"},
          {"trial", world, "--algorithm", "timer", "--seed", "1", "--layout", "-3"}, {"no-such-subcommand"}}},
        {"troupe-import-stage", {{"--no-such-option"}, {}, {world}, {"no-such.world"}}},  // a YAML world is no Stage world
#ifdef TROUPE_HAVE_VIEW
        {"troupe-view", {{"--no-such-option"}, {"render"}, {"--port", "70000"}, {"--fps", "0"}}},
#endif
    };
    for (const BadLines& p : programs) {
        for (const auto& line : p.lines) {
            std::vector<std::string> args{kBin + "/" + p.program};
            args.insert(args.end(), line.begin(), line.end());
            std::string shown;
            for (const auto& a : line) shown += " " + a;
            EXPECT_EQ(exit_status(s, args), troupe::kExitUsage) << p.program << shown << "\n" << s.log_text();
        }
        EXPECT_EQ(exit_status(s, {kBin + "/" + p.program, "--help"}), troupe::kExitOk) << p.program << " --help";
    }
}

#ifdef TROUPE_HAVE_BENCH
// A benchmark's world loader throws for a world that is not there; nothing in
// the benchmark caught it, and it ended in std::terminate (status 134).
TEST(ProgramTop, ABenchmarkGivenAMissingWorldNamesItAndExitsWithAStatusNotASignal) {
    Scene s;
    const std::string missing = s.path("no-such-world.yaml");
    for (const std::string program : {"troupe-bench-core", "troupe-bench-controllers", "troupe-bench-soak"}) {
        std::ofstream(s.log(), std::ios::trunc).close();
        EXPECT_EQ(exit_status(s, {kBin + "/" + program, "--world", missing}), troupe::kExitFailure) << program << "\n"
                                                                                                     << s.log_text();
        EXPECT_NE(s.log_text().find(program + ": the world file '" + missing + "'"), std::string::npos) << s.log_text();
    }
}
#endif

// Under AddressSanitizer a limit on address space stops the program before main
// (the sanitizer reserves terabytes of it), so this case runs in the other builds.
#ifndef __SANITIZE_ADDRESS__
// A world whose YAML needs more memory than the process may have: the parser's
// std::bad_alloc is no WorldFileError, and nothing around the world load caught
// it (the server died of SIGABRT, status 134).
TEST(ProgramTop, TheServerOutOfMemoryWhileLoadingAWorldSaysSoAndExitsOne) {
    Scene s;
    std::ofstream world(s.path("huge.yaml"));
    world << Scene::text_of_file(troupe::test::kEnv1) << "\nhuge: [";
    for (int i = 0; i < 2000000; ++i) world << "0,";
    world << "0]\n";
    world.close();
    const int status = exit_status(s, {"/bin/sh", "-c", "ulimit -v 200000 && exec \"$0\" \"$@\"", kBin + "/troupe-server",
                                       s.path("huge.yaml"), "--lcm-url", s.url()});
    EXPECT_EQ(status, troupe::kExitFailure) << s.log_text();
    EXPECT_NE(s.log_text().find("troupe-server: out of memory"), std::string::npos) << s.log_text();
}
#endif

// The algorithms' table as a user reads it: every algorithm with its keys and
// their defaults, and exit 0; an unknown name is refused naming the ones there are.
TEST(ProgramTop, TroupeRobotAlgorithmsListsTheFourWithTheirKeys) {
    Scene s;
    ASSERT_EQ(exit_status(s, {kBin + "/troupe-robot", "--algorithms"}), troupe::kExitOk) << s.log_text();
    const std::string out = s.log_text();
    for (const char* line : {"standard (Standard): ", "  keys: none", "timer (Timer-based): ", "  timer.alarm_steps.red = 0  ",
                             "  timer.alarm_steps.green = 750  ", "  timer.alarm_steps.blue = 1500  ", "probabilistic (Probabilistic): ",
                             "  probabilistic.p_ignore.green = 0.065  ", "  probabilistic.p_drop.blue = 0.12  ",
                             "  reports: ignore_draw, drop_draw", "response_threshold (Response-threshold): ",
                             "  response_threshold.threshold.green = 750  ", "  response_threshold.steepness = 2  ",
                             "  response_threshold.stimulus_rate_per_step = 1  ", "  response_threshold.work_relief_per_step = 3  ",
                             "  response_threshold.threshold_spread = 0.2  ", "  reports: stimulus.red, stimulus.green"})
        EXPECT_NE(out.find(line), std::string::npos) << "no '" << line << "' in\n" << out;
    Scene bad;
    EXPECT_EQ(exit_status(bad, {kBin + "/troupe-robot", "--robot", "r", "--algorithm", "greedy"}), troupe::kExitUsage);
    EXPECT_NE(bad.log_text().find("standard, timer, probabilistic or response_threshold"), std::string::npos) << bad.log_text();
}
