// Scenario tests of what the programs read: a FIFO, /dev/zero or /dev/null
// named as a world, parameter, events, experiment or secret file is a clear
// error at once (exit 2), never a read that blocks or fills memory; a secret
// others may read is refused; a robot name whose channels LCM would refuse
// is refused before any robot attaches. Each program runs for real, under a
// timeout, so a test fails (rather than hangs) when an open blocks.
#include "message_auth.hpp"
#include "scenario.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <string>
#include <vector>

using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

// A FIFO in the scene's folder, with no writer: an open for reading of it blocks.
std::string make_fifo(const Scene& s, const std::string& name) {
    const std::string path = s.path(name);
    EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0) << path;
    return path;
}

// Runs a program to its end (at most 10 s) and returns its exit status (-1: still running).
int run(const Scene& s, std::vector<std::string> args) {
    Process p(args, s.log());
    return p.wait_for(10s);
}

std::string world_with_robot(const std::string& name) {
    return "name: names\ntime_limit_s: 5\narena: {width_m: 6, height_m: 6}\n"
           "home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}\n"
           "robots:\n  - {name: " + name + ", x_m: 3, y_m: 3, heading_deg: 180}\n";
}

bool logged(const Scene& s, const std::string& text) { return s.log_text().find(text) != std::string::npos; }

}  // namespace

TEST(InputScenario, TheServerRefusesAFifoOrADeviceAsItsWorldOrItsSecretAtOnce) {
    Scene s;
    const std::string fifo = make_fifo(s, "fifo");
    for (const std::string& world : {fifo, std::string("/dev/zero"), std::string("/dev/null")})
        EXPECT_EQ(run(s, {kBin + "/troupe-server", world, "--lcm-url", s.url()}), 2) << world << "\n" << s.log_text();
    EXPECT_TRUE(logged(s, "the world file '" + fifo + "' is a FIFO, not a regular file")) << s.log_text();
    EXPECT_TRUE(logged(s, "the world file '/dev/zero' is a character device")) << s.log_text();
    for (const std::string& secret : {fifo, std::string("/dev/zero"), std::string("/dev/null")})
        EXPECT_EQ(run(s, {kBin + "/troupe-server", troupe::test::kEnv1, "--lcm-url", s.url(), "--secret-file", secret}), 2)
            << secret << "\n" << s.log_text();
    EXPECT_TRUE(logged(s, "--secret-file: the secret file '" + fifo + "' is a FIFO")) << s.log_text();
    EXPECT_TRUE(logged(s, "--secret-file: the secret file '/dev/zero' is a character device")) << s.log_text();
}

TEST(InputScenario, ASpinOutOfRangeOrInRealTimeIsRefusedByName) {
    Scene s;
    for (const char* spin : {"-1", "100001", "lots"})
        EXPECT_EQ(run(s, {kBin + "/troupe-server", troupe::test::kEnv1, "--lcm-url", s.url(), "--spin-us", spin}), 2) << spin << "\n" << s.log_text();
    const std::string log = s.log_text();
    std::size_t named = 0;
    for (std::size_t at = log.find("--spin-us"); at != std::string::npos; at = log.find("--spin-us", at + 1)) ++named;
    EXPECT_GE(named, 3u) << "each refusal names the option\n" << log;
    EXPECT_EQ(run(s, {kBin + "/troupe-server", troupe::test::kEnv1, "--lcm-url", s.url(), "--spin-us", "100", "--realtime", "2"}), 2)
        << s.log_text();
    EXPECT_TRUE(logged(s, "troupe-server: --spin-us is for lock-step")) << s.log_text();
}

TEST(InputScenario, ASecretFileOthersMayReadIsRefusedWithTheChmodThatMendsIt) {
    Scene s;
    const std::string secret = s.path("secret");
    troupe::TrialSecret::write_fresh(secret);
    ASSERT_EQ(::chmod(secret.c_str(), 0644), 0);
    for (const std::string program : {"troupe-server", "troupe-robot"}) {
        std::vector<std::string> args{kBin + "/" + program, "--lcm-url", s.url(), "--secret-file", secret};
        if (program == "troupe-server") args.insert(args.begin() + 1, troupe::test::kEnv1);
        else args.insert(args.end(), {"--robot", "robot0", "--algorithm", "timer"});
        EXPECT_EQ(run(s, args), 2) << program << "\n" << s.log_text();
    }
    EXPECT_TRUE(logged(s, "troupe-server: --secret-file: the secret file '" + secret + "' has mode 0644")) << s.log_text();
    EXPECT_TRUE(logged(s, "troupe-robot: --secret-file: the secret file '" + secret + "' has mode 0644")) << s.log_text();
    EXPECT_TRUE(logged(s, "chmod 600 " + secret)) << s.log_text();
}

TEST(InputScenario, TheRobotRefusesAFifoOrADeviceAsItsParameterFile) {
    Scene s;
    const std::string fifo = make_fifo(s, "fifo");
    for (const std::string& params : {fifo, std::string("/dev/zero"), std::string("/dev/null")})
        EXPECT_EQ(run(s, {kBin + "/troupe-robot", "--robot", "robot0", "--algorithm", "timer", "--lcm-url", s.url(), "--params", params}), 2)
            << params << "\n" << s.log_text();
    EXPECT_TRUE(logged(s, "troupe-robot: the parameter file '" + fifo + "' is a FIFO")) << s.log_text();
    EXPECT_TRUE(logged(s, "troupe-robot: the parameter file '/dev/null' is a character device")) << s.log_text();
}

TEST(InputScenario, TroupeRunRefusesAFifoOrADeviceAsAWorldParameterEventsOrExperimentFile) {
    Scene s;
    const std::string fifo = make_fifo(s, "fifo");
    const std::string env1 = troupe::test::kEnv1;
    const std::string trial = kBin + "/troupe-run";
    // A trial whose world or parameter file cannot be read fails (exit 1, its folder says why); a bad
    // events or experiment file is a bad command line (exit 2). Either at once.
    for (const std::string& file : {fifo, std::string("/dev/zero"), std::string("/dev/null")}) {
        EXPECT_EQ(run(s, {trial, "trial", file, "--algorithm", "timer", "--seed", "1", "--out", s.path("t1")}), 1) << file << "\n" << s.log_text();
        // A --set makes troupe-run rewrite the parameter file: /dev/null must not pass as an empty one.
        EXPECT_EQ(run(s, {trial, "trial", env1, "--algorithm", "timer", "--seed", "1", "--params", file, "--set", "random_walk.forward_mps=0.2",
                          "--out", s.path("t2")}), 1) << file << "\n" << s.log_text();
        EXPECT_EQ(run(s, {trial, "trial", env1, "--algorithm", "timer", "--seed", "1", "--events", file, "--out", s.path("t3")}), 2)
            << file << "\n" << s.log_text();
        EXPECT_EQ(run(s, {trial, "experiment", file, "--out", s.path("e")}), 2) << file << "\n" << s.log_text();
    }
    EXPECT_TRUE(logged(s, "cannot prepare the world: the world file '" + fifo + "' is a FIFO")) << s.log_text();
    EXPECT_TRUE(logged(s, "cannot prepare the parameters: the parameter file '/dev/null' is a character device")) << s.log_text();
    EXPECT_TRUE(logged(s, "the events file '" + fifo + "' is a FIFO")) << s.log_text();
    EXPECT_TRUE(logged(s, "the experiment file '/dev/zero' is a character device")) << s.log_text();
    EXPECT_FALSE(fs::exists(s.path("t2/results.json")));
}

TEST(InputScenario, ARobotNameWhoseChannelsLcmWouldRefuseIsRefusedByServerAndRobot) {
    Scene s;
    // TROUPE/NAME/STATE may have 63 characters: a name of 50 fits, one of 51 does not.
    const std::string fits(50, 'r'), too_long(51, 'r'), far_too_long(55, 'r');
    for (const std::string& name : {too_long, far_too_long}) {
        const std::string world = s.write_world("w" + std::to_string(name.size()) + ".yaml", world_with_robot(name));
        EXPECT_EQ(run(s, {kBin + "/troupe-server", world, "--lcm-url", s.url()}), 2) << s.log_text();
        EXPECT_EQ(run(s, {kBin + "/troupe-robot", "--robot", name, "--algorithm", "timer", "--lcm-url", s.url()}), 2) << s.log_text();
    }
    EXPECT_TRUE(logged(s, "troupe-server: " + s.path("w51.yaml") + ": '" + too_long + "' is 51 characters")) << s.log_text();
    EXPECT_TRUE(logged(s, "with the channel prefix 'TROUPE' a robot's name has at most 50 characters")) << s.log_text();
    EXPECT_TRUE(logged(s, "troupe-robot: --robot: '" + too_long + "' is 51 characters")) << s.log_text();
    // Under a shorter prefix the same name fits; a longer one refuses a shorter name.
    const std::string world = s.write_world("fits.yaml", world_with_robot(fits));
    EXPECT_EQ(run(s, {kBin + "/troupe-server", world, "--lcm-url", s.url(), "--channel-prefix", "LONGERPREFIX", "--start-wait-ms", "0"}), 2)
        << s.log_text();
    EXPECT_TRUE(logged(s, "with the channel prefix 'LONGERPREFIX' a robot's name has at most 44 characters")) << s.log_text();
    // A join event of such a robot is refused at load too, before the trial starts.
    const std::string join = s.write_world("join.yaml", world_with_robot("robot0") + "events:\n  - {at_s: 1, event: robot_join, robot: " +
                                                             too_long + ", to: random}\n");
    EXPECT_EQ(run(s, {kBin + "/troupe-server", join, "--lcm-url", s.url()}), 2) << s.log_text();
    EXPECT_TRUE(logged(s, "troupe-server: " + join + ": '" + too_long + "' is 51 characters")) << s.log_text();
}

TEST(InputScenario, ARobotWithTheLongestNameThatFitsRunsItsTrialToTheEnd) {
    Scene s;
    const std::string name(50, 'r');
    const std::string world = s.write_world("w.yaml", world_with_robot(name));
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json")},
                   s.log());
    Process robot({kBin + "/troupe-robot", "--robot", name, "--algorithm", "timer", "--lcm-url", s.url()}, s.log());
    ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
    EXPECT_EQ(robot.wait_for(10s), 0) << s.log_text();
    const auto r = s.results("r.json");
    EXPECT_EQ(r["counters"]["detaches_deadline"], 0) << s.log_text();
    EXPECT_EQ(r["robots"].size(), 1u) << r.dump();
}
