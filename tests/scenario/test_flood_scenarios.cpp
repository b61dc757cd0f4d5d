// Scenario tests of a trial that loses its traffic or its team: a flood of
// forged commands on the command lane (it may slow the trial, never change
// its result), and a server whose robots are all gone (it waits for them,
// then ends the trial as interrupted instead of simulating an empty world).
#include "exit_status.hpp"
#include "scenario.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <memory>
#include <string>
#include <vector>

using nlohmann::json;
using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
using troupe::test::kEnv1;
using namespace std::chrono_literals;

namespace {

// `troupe-run trial` of env1 as a user runs it (a fresh secret, four troupe-robot processes, unpaced).
std::unique_ptr<Process> start_trial(const Scene& s, const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{kBin + "/troupe-run", "trial", kEnv1, "--algorithm", "timer", "--seed", "7",
                                  "--lcm-url", s.url(), "--out", s.path(out)};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(args, s.log());
}

json results_of(const Scene& s, const std::string& out) { return s.results(out + "/results.json"); }

std::string two_robot_world(double time_limit_s) {
    return "name: team\ntime_limit_s: " + std::to_string(time_limit_s) +
           "\narena: {width_m: 6, height_m: 6}\nhome: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}\n"
           "robots:\n  - {name: robot0, x_m: 3, y_m: 2, heading_deg: 0}\n  - {name: robot1, x_m: 3, y_m: 4, heading_deg: 0}\n";
}

Process scripted_robot(const Scene& s, const std::string& name) {
    return Process({kBin + "/troupe-scripted-robot", "--robot", name, "--lcm-url", s.url(), "--mode", "wander"}, s.log());
}

}  // namespace

// Forged commands, each with a MAC of random bytes and padded to cost the server work, sent as
// fast as the kernel takes them while the trial runs: the server drops many in the kernel and
// refuses the rest, but every robot's answer gets through in the end, so the trial ends as it
// would have without them (it once lost all four robots at one deadline and ran empty to its time limit).
TEST(FloodScenario, AFloodOfForgedCommandsSlowsATrialButLeavesItsResult) {
    Scene s;
    ASSERT_EQ(start_trial(s, "clean")->wait_for(120s), 0) << s.log_text();
    const json clean = results_of(s, "clean");
    ASSERT_EQ(clean["status"], "done");

    auto flooded_trial = start_trial(s, "flooded");
    std::this_thread::sleep_for(500ms);
    Process flood({kBin + "/troupe-test-flood", "--lcm-url", s.url(), "--padding", "8000", "--seconds", "3", "--count",
                   "100000000"},
                  s.log());
    EXPECT_EQ(flood.wait_for(20s), 0) << s.log_text();
    ASSERT_EQ(flooded_trial->wait_for(120s), 0) << s.log_text();
    const json flooded = results_of(s, "flooded");
    EXPECT_EQ(flooded["status"], "done") << s.log_text();
    EXPECT_EQ(flooded["steps"], clean["steps"]);
    EXPECT_EQ(flooded["state_hash"], clean["state_hash"]) << "the flood changed the trial";
    EXPECT_EQ(flooded["deposits"], clean["deposits"]);
    EXPECT_EQ(flooded["counters"]["detaches_deadline"], 0);
    EXPECT_GT(flooded["counters"]["bad_mac"].get<int>(), 1000) << "the server counted the forged commands it read";
    EXPECT_GT(flooded["counters"]["garbled"].get<int>(), 100) << "and the ones that did not decode";
    EXPECT_EQ(clean["counters"]["bad_mac"], 0);
}

// A lock-step server whose robot processes all die does not simulate an empty world to its time
// limit: it waits (--start-wait-ms) for one to come back, goes on when one does, and otherwise
// ends the trial at once as interrupted (end_reason no_robots, exit status 3).
TEST(FloodScenario, ALockStepServerWhoseRobotsAreAllGoneWaitsForThemThenEndsInterrupted) {
    Scene s;
    const std::string world = s.write_world("w.yaml", two_robot_world(3000));
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json"), "--seed", "3",
                    "--deadline-ms", "300", "--start-wait-ms", "2000", "--pace", "50"},
                   s.log());
    {
        Process a = scripted_robot(s, "robot0");
        Process b = scripted_robot(s, "robot1");
        ASSERT_TRUE(s.wait_for_log("robot robot1 attached", 10s)) << s.log_text();
        std::this_thread::sleep_for(500ms);
        a.kill(SIGKILL);
        b.kill(SIGKILL);
        ASSERT_TRUE(s.wait_for_log("no robot attached at step", 5s)) << s.log_text();
    }
    {
        // One comes back within the wait: the trial goes on with it.
        Process again = scripted_robot(s, "robot0");
        std::this_thread::sleep_for(1500ms);
        ASSERT_TRUE(server.running()) << s.log_text();
        again.kill(SIGKILL);
    }
    const auto gone = std::chrono::steady_clock::now();
    EXPECT_EQ(server.wait_for(15s), troupe::kExitServerStopped) << s.log_text();
    // Its deadline (0.3 s), the wait (2 s), and the results written: well within 6 s.
    EXPECT_LT(std::chrono::steady_clock::now() - gone, 6s);
    const json r = s.results("r.json");
    EXPECT_EQ(r["status"], "interrupted");
    EXPECT_EQ(r["end_reason"], "no_robots");
    EXPECT_FALSE(r["complete"].get<bool>());
    EXPECT_LT(r["steps"].get<int>(), 10000) << "it went on stepping without robots";
    EXPECT_EQ(r["counters"]["attaches"], 3);
    EXPECT_EQ(r["counters"]["detaches_deadline"], 3);
}

// In real time the same: a robot that leaves takes the last robot away; the server does not go on
// at wall-clock pace to a time limit of hours, it waits and ends the trial as interrupted.
TEST(FloodScenario, ARealTimeServerWhoseRobotsAllLeftWaitsThenEndsInterrupted) {
    Scene s;
    const std::string world = s.write_world("w.yaml", two_robot_world(3000));
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json"), "--realtime", "1",
                    "--start-wait-ms", "1500"},
                   s.log());
    std::vector<std::unique_ptr<Process>> robots;
    for (const char* name : {"robot0", "robot1"})
        robots.push_back(std::make_unique<Process>(
            std::vector<std::string>{kBin + "/troupe-robot", "--robot", name, "--algorithm", "standard", "--lcm-url", s.url()},
            s.log()));
    ASSERT_TRUE(s.wait_for_log("robot robot1 attached", 10s)) << s.log_text();
    std::this_thread::sleep_for(500ms);
    for (auto& r : robots) {
        r->kill(SIGTERM);  // troupe-robot says it is leaving
        EXPECT_EQ(r->wait_for(5s), 0) << s.log_text();
    }
    EXPECT_EQ(server.wait_for(10s), troupe::kExitServerStopped) << s.log_text();
    const json r = s.results("r.json");
    EXPECT_EQ(r["status"], "interrupted");
    EXPECT_EQ(r["end_reason"], "no_robots");
    EXPECT_EQ(r["counters"]["detaches_requested"], 2);
}

// Robots killed by the world's own events are part of the trial: with the whole team killed for a
// while (troupe-run kills their processes and starts them again), the trial runs on to its end, and
// ends as it does in process.
TEST(FloodScenario, ATeamKilledByScriptedEventsAndRecoveredIsTheSameTrialOverLcmAndInProcess) {
    Scene s;
    std::ofstream events(s.path("events.yaml"));
    events << "events:\n";
    for (int i = 0; i < 4; ++i)
        events << "  - {at_s: 10, event: robot_fail, robot: robot" << i << ", mode: kill}\n"
               << "  - {at_s: 15, event: robot_recover, robot: robot" << i << "}\n";
    events.close();
    json results[2];
    const char* engines[] = {"lcm", "inprocess"};
    for (int k = 0; k < 2; ++k) {
        auto p = start_trial(s, engines[k], {"--engine", engines[k], "--time-limit-s", "40", "--events", s.path("events.yaml")});
        ASSERT_EQ(p->wait_for(120s), 0) << s.log_text();
        results[k] = troupe::test::trial_of(results_of(s, engines[k]));
    }
    EXPECT_EQ(results[0]["status"], "truncated");
    EXPECT_EQ(results[0]["steps"], 400);
    EXPECT_EQ(results[0].dump(1), results[1].dump(1));
}
