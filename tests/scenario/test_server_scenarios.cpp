// Scenario tests: a real troupe-server and real robot processes talking over
// real LCM (UDP multicast), each test in its own network namespace (see
// in_netns.sh) and on its own port. Each asserts what a user would check in
// the results file or on the wire.
#include "scenario.hpp"
#include "status_watch.hpp"

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/supervisor_cmd_t.hpp>
#include <troupe_lcm/world_event_t.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

using nlohmann::json;
using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::StatusWatch;
using troupe::test::kBin;
using namespace std::chrono_literals;

namespace {

std::string one_robot_world(double time_limit_s, const std::string& pucks = "") {
    return "name: scenario\ntime_limit_s: " + std::to_string(time_limit_s) +
           "\narena: {width_m: 6, height_m: 6}\n"
           "home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}\n" + pucks +
           "robots:\n  - {name: robot0, x_m: 3, y_m: 3, heading_deg: 180}\n";
}

// Two robots west of a red and a blue puck: a trial whose robots meet and whose pucks they may push.
std::string two_robots_two_pucks_world(double time_limit_s) {
    return "name: two\ntime_limit_s: " + std::to_string(time_limit_s) +
           "\narena: {width_m: 6, height_m: 6}\n"
           "home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}\n"
           "pucks: {list: [{x_m: 4, y_m: 3, colour: red}, {x_m: 4.5, y_m: 3, colour: blue}]}\n"
           "robots:\n  - {name: robot0, x_m: 2, y_m: 2, heading_deg: 0}\n  - {name: robot1, x_m: 2, y_m: 4, heading_deg: 0}\n";
}

std::vector<std::string> server_args(const Scene& s, const std::string& world, const std::string& results, int offset = 0) {
    return {kBin + "/troupe-server", world, "--lcm-url", s.url(offset), "--results", s.path(results), "--seed", "5",
            "--deadline-ms", "500"};
}

std::vector<std::string> robot_args(const Scene& s, const std::string& name, std::vector<std::string> extra, int offset = 0) {
    std::vector<std::string> a{kBin + "/troupe-scripted-robot", "--robot", name, "--lcm-url", s.url(offset)};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

}  // namespace

TEST(Scenario, RobotAttachesAndTheClockAdvancesInLockStep) {
    Scene s;
    const std::string world = s.write_world("w.yaml", one_robot_world(30));
    Process server(server_args(s, world, "r.json"), s.log());
    Process robot(robot_args(s, "robot0", {"--mode", "spin", "--forward", "0.2", "--turn", "0"}), s.log());
    ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
    EXPECT_EQ(robot.wait_for(5s), 0) << "the robot should exit when the trial ends\n" << s.log_text();
    const json r = s.results("r.json");
    EXPECT_EQ(r["steps"], 300);
    EXPECT_EQ(r["end_reason"], "time_limit");
    EXPECT_TRUE(r["complete"].get<bool>());
    EXPECT_EQ(r["counters"]["attaches"], 1);
    EXPECT_EQ(r["counters"]["detaches_deadline"], 0);
    // Every one of the 300 steps was driven: 0.2 m/s west for 30 s from x = 3 reaches the wall.
    EXPECT_NEAR(r["robots"][0]["x_m"].get<double>(), 0.15, 0.05);
}

TEST(Scenario, RobotFetchesAPuckHomeAndUtilIsInTheResults) {
    Scene s;
    // One green puck and nothing else: PropRed counts as 1, so the deposit earns the full score.
    const std::string world = s.write_world(
        "w.yaml", one_robot_world(120, "pucks: {list: [{x_m: 2.2, y_m: 3.5, colour: green}]}\n"));
    Process server(server_args(s, world, "r.json"), s.log());
    Process robot(robot_args(s, "robot0", {"--mode", "fetch", "--target-x", "2.2", "--target-y", "3.5", "--home-x", "1.0"}), s.log());
    ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
    const json r = s.results("r.json");
    EXPECT_EQ(r["end_reason"], "all_pucks_home") << s.log_text();
    ASSERT_EQ(r["deposits"].size(), 1u);
    EXPECT_EQ(r["deposits"][0]["colour"], "green");
    EXPECT_EQ(r["deposits"][0]["robot"], "robot0");
    EXPECT_DOUBLE_EQ(r["util_final"].get<double>(), 100.0);
    EXPECT_EQ(r["colours"]["green"]["home"], 1);
    EXPECT_EQ(r["colours"]["green"]["completed_step"], r["deposits"][0]["step"]);
}

TEST(Scenario, KilledRobotIsDetachedAndTheTrialFinishes) {
    Scene s;
    const std::string world = s.write_world("w.yaml",
        "name: two\ntime_limit_s: 40\narena: {width_m: 6, height_m: 6}\n"
        "home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}\n"
        "robots:\n  - {name: robot0, x_m: 3, y_m: 2, heading_deg: 0}\n  - {name: robot1, x_m: 3, y_m: 4, heading_deg: 0}\n");
    Process server(server_args(s, world, "r.json"), s.log());
    Process a(robot_args(s, "robot0", {"--mode", "wander"}), s.log());
    Process b(robot_args(s, "robot1", {"--mode", "wander", "--die-at-step", "100"}), s.log());
    ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
    EXPECT_EQ(b.wait_for(1s), 9);  // it crashed as scripted
    const json r = s.results("r.json");
    EXPECT_EQ(r["steps"], 400);
    EXPECT_TRUE(r["complete"].get<bool>());
    EXPECT_EQ(r["counters"]["detaches_deadline"], 1);
    EXPECT_EQ(r["robot_detaches"]["robot1"], 1);
    EXPECT_FALSE(r["robot_detaches"].contains("robot0"));
}

TEST(Scenario, RobotAttachesLateAndReattachesAfterACrash) {
    Scene s;
    const std::string world = s.write_world("w.yaml",
        "name: two\ntime_limit_s: 300\narena: {width_m: 6, height_m: 6}\n"
        "home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}\n"
        "robots:\n  - {name: robot0, x_m: 3, y_m: 2, heading_deg: 0}\n  - {name: robot1, x_m: 3, y_m: 4, heading_deg: 0}\n");
    auto args = server_args(s, world, "r.json");
    args.insert(args.end(), {"--start-wait-ms", "2000"});
    Process server(args, s.log());
    // robot0 paces the trial: 3000 steps at >= 2 ms each take at least 6 s.
    // The server gives up waiting for robot1 after 2 s and starts with robot0 alone.
    Process a(robot_args(s, "robot0", {"--mode", "wander", "--slow-ms", "2"}), s.log());
    std::this_thread::sleep_for(3s);
    {
        Process late(robot_args(s, "robot1", {"--mode", "wander", "--die-at-step", "1200"}), s.log());
        EXPECT_EQ(late.wait_for(30s), 9) << s.log_text();
    }
    Process again(robot_args(s, "robot1", {"--mode", "wander"}), s.log());
    ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
    const json r = s.results("r.json");
    EXPECT_TRUE(r["complete"].get<bool>());
    EXPECT_EQ(r["counters"]["attaches"], 3) << s.log_text();  // robot0, robot1 late, robot1 again
    // The new process may re-attach before the dead one's deadline passes, so
    // robot1 is detached at most once.
    EXPECT_LE(r["robot_detaches"].value("robot1", 0), 1);
    EXPECT_EQ(again.wait_for(5s), 0);
}

TEST(Scenario, TwoServersSideBySideDoNotHearEachOther) {
    Scene s;
    const std::string world = s.write_world("w.yaml", one_robot_world(20));
    Process server_a(server_args(s, world, "a.json", 0), s.log());
    Process server_b(server_args(s, world, "b.json", 1), s.log());
    Process robot_a(robot_args(s, "robot0", {"--mode", "spin", "--forward", "0.2"}, 0), s.log());
    Process robot_b(robot_args(s, "robot0", {"--mode", "idle"}, 1), s.log());
    ASSERT_EQ(server_a.wait_for(60s), 0) << s.log_text();
    ASSERT_EQ(server_b.wait_for(60s), 0) << s.log_text();
    const json a = s.results("a.json"), b = s.results("b.json");
    EXPECT_EQ(a["counters"]["attaches"], 1);
    EXPECT_EQ(b["counters"]["attaches"], 1);
    EXPECT_EQ(a["counters"]["foreign_trial"], 0);
    EXPECT_EQ(b["counters"]["foreign_trial"], 0);
    EXPECT_LT(a["robots"][0]["x_m"].get<double>(), 2.0);   // drove
    EXPECT_DOUBLE_EQ(b["robots"][0]["x_m"].get<double>(), 3.0);  // stood still
}

TEST(Scenario, GarbageOnEveryChannelIsCountedAndNeverCrashesTheServer) {
    Scene s;
    const std::string world = s.write_world("w.yaml", one_robot_world(60));
    Process server(server_args(s, world, "r.json"), s.log());
    Process robot(robot_args(s, "robot0", {"--mode", "wander", "--slow-ms", "1"}), s.log());
    lcm::LCM lcm(s.url());
    ASSERT_TRUE(lcm.good());
    std::mt19937 bytes(7);  // test input only, not simulation randomness
    const char* channels[] = {"TROUPE/robot0/CMD", "TROUPE/ghost/CMD", "TROUPE/ATTACH", "TROUPE/DETACH", "TROUPE/SUPERVISOR"};
    for (int k = 0; k < 4000 && server.running(); ++k) {
        std::vector<std::uint8_t> junk(1 + bytes() % 600);
        for (auto& b : junk) b = static_cast<std::uint8_t>(bytes());
        lcm.publish(channels[k % 5], junk.data(), static_cast<unsigned>(junk.size()));
        if (k % 4 == 0) {  // well-formed but wrong: foreign trial, NaN speeds
            troupe_lcm::robot_cmd_t cmd{};
            cmd.header = {12345, k, "robot0"};
            cmd.position2d.vx_mps = std::nan("");
            cmd.position2d.va_radps = 1e9;
            lcm.publish("TROUPE/robot0/CMD", &cmd);
        }
        if (k % 50 == 0) std::this_thread::sleep_for(1ms);
    }
    ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
    const json r = s.results("r.json");
    EXPECT_TRUE(r["complete"].get<bool>());
    EXPECT_EQ(r["steps"], 600);
    EXPECT_GT(r["counters"]["garbled"].get<int>(), 1000);
    EXPECT_GT(r["counters"]["foreign_trial"].get<int>(), 100);
    EXPECT_EQ(r["counters"]["detaches_deadline"], 0) << "garbage must not starve the real robot";
}

TEST(Scenario, AChannelPrefixThatIsNotAPlainNameIsRefusedAtTheCommandLineNamingIt) {
    Scene s;
    // A prefix goes into LCM's subscription patterns (regular expressions): "A(" would subscribe to nothing.
    for (const std::string program : {"troupe-server", "troupe-robot", "troupe-scripted-robot"}) {
        std::vector<std::string> args{kBin + "/" + program, "--lcm-url", s.url(), "--channel-prefix", "A("};
        if (program == "troupe-server") args.insert(args.begin() + 1, troupe::test::kEnv1);
        else args.insert(args.end(), {"--robot", "robot0"});
        Process p(args, s.log());
        EXPECT_EQ(p.wait_for(5s), 2) << program << "\n" << s.log_text();
    }
    EXPECT_NE(s.log_text().find("troupe-server: --channel-prefix: 'A(' may hold only letters"), std::string::npos) << s.log_text();
    EXPECT_NE(s.log_text().find("troupe-robot: --channel-prefix: 'A('"), std::string::npos) << s.log_text();
}

TEST(Scenario, SignalWritesResultsMarkedIncomplete) {
    Scene s;
    const std::string world = s.write_world("w.yaml", one_robot_world(600));
    Process server(server_args(s, world, "r.json"), s.log());
    Process robot(robot_args(s, "robot0", {"--mode", "wander", "--slow-ms", "2"}), s.log());
    std::this_thread::sleep_for(1500ms);
    server.kill(SIGTERM);
    EXPECT_EQ(server.wait_for(10s), 3);
    const json r = s.results("r.json");
    EXPECT_FALSE(r["complete"].get<bool>());
    EXPECT_EQ(r["end_reason"], "signal");
    EXPECT_GT(r["steps"].get<int>(), 10);
    EXPECT_EQ(robot.wait_for(5s), 0) << "the robot leaves when the server says the trial is over";
}

TEST(Scenario, SameSeedSameWorldGivesTheSameTrajectory) {
    Scene s;
    const std::string world = s.write_world("w.yaml", two_robots_two_pucks_world(60));
    std::string hashes[2];
    for (int run = 0; run < 2; ++run) {
        const std::string file = "r" + std::to_string(run) + ".json";
        Process server(server_args(s, world, file), s.log());
        Process a(robot_args(s, "robot0", {"--mode", "wander", "--turn", "0.2"}), s.log());
        Process b(robot_args(s, "robot1", {"--mode", "wander", "--turn", "-0.3"}), s.log());
        ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
        hashes[run] = s.results(file)["state_hash"];
    }
    EXPECT_EQ(hashes[0], hashes[1]);
}

TEST(Scenario, RealTimeModeKeepsWallClockPaceAndStopsASilentRobot) {
    Scene s;
    const std::string world = s.write_world("w.yaml", one_robot_world(20));
    auto args = server_args(s, world, "r.json");
    args.insert(args.end(), {"--realtime", "10", "--watchdog-ms", "300"});
    Process server(args, s.log());
    // Drives west at 0.3 m/s and dies at step 50 (5 simulated s): the watchdog must stop it.
    Process robot(robot_args(s, "robot0", {"--mode", "spin", "--forward", "0.3", "--die-at-step", "50"}), s.log());
    ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
    const json r = s.results("r.json");
    EXPECT_EQ(r["mode"], "realtime");
    EXPECT_EQ(r["steps"], 200);
    // 20 simulated seconds at 10x take about 2 wall seconds.
    EXPECT_GT(r["stepping_wall_time_s"].get<double>(), 1.8);
    EXPECT_LT(r["stepping_wall_time_s"].get<double>(), 4.0);
    EXPECT_EQ(r["counters"]["watchdog_stops"], 1);
    // It drove 5 s, then at most the watchdog (0.3 wall s = 3 simulated s at 10x)
    // more, and stopped well short of the wall at x = 0.15.
    const double x = r["robots"][0]["x_m"].get<double>();
    EXPECT_GT(x, 3.0 - 0.3 * 8.6) << x;
    EXPECT_LT(x, 3.0 - 0.3 * 5.0) << x;
}

// --round-times: where a lock-step round's wall time goes, in results.json. A robot that
// sleeps 5 ms before each answer shows as the wait for the robots, not as the server's step.
TEST(Scenario, RoundTimesShowASlowRobotAsTheWaitForItsCommand) {
    Scene s;
    const std::string world = s.write_world("w.yaml", one_robot_world(5));
    {
        Process server(server_args(s, world, "plain.json"), s.log());
        Process robot(robot_args(s, "robot0", {"--mode", "wander"}), s.log());
        ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
    }
    EXPECT_FALSE(s.results("plain.json").contains("round_times_us")) << "only when asked for";
    auto args = server_args(s, world, "r.json");
    args.push_back("--round-times");
    Process server(args, s.log());
    Process robot(robot_args(s, "robot0", {"--mode", "wander", "--slow-ms", "5"}), s.log());
    ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
    const json r = s.results("r.json");
    ASSERT_EQ(r["steps"], 50);
    const json& t = r["round_times_us"];
    for (const char* phase : {"prepare", "readings_out", "await", "step", "round"}) {
        SCOPED_TRACE(phase);
        ASSERT_TRUE(t.contains(phase)) << t.dump();
        // Every step's phases; a round runs from one step's readings to the next one's.
        EXPECT_EQ(t[phase]["rounds"], std::string(phase) == "round" ? 49 : 50);
        EXPECT_LE(t[phase]["p50"].get<double>(), t[phase]["p90"].get<double>());
        EXPECT_LE(t[phase]["p90"].get<double>(), t[phase]["p99"].get<double>());
        EXPECT_LE(t[phase]["p99"].get<double>(), t[phase]["max"].get<double>());
    }
    // The robot may take its readings (and begin its sleep) before the server has read the clock after sending.
    EXPECT_GE(t["await"]["p50"].get<double>(), 4500.0) << t.dump();
    EXPECT_LT(t["step"]["p50"].get<double>(), t["await"]["p50"].get<double>()) << t.dump();
    EXPECT_GE(t["round"]["p50"].get<double>(), t["await"]["p50"].get<double>()) << t.dump();
}

namespace {
// A process's main thread: its time on a core and how often it went to sleep (voluntary
// context switches), so far. Neither grows with the load of other processes.
struct MainThread {
    double on_cpu_s = -1.0;
    long sleeps = -1;
};
MainThread main_thread(pid_t pid) {
    const std::string task = "/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid);
    MainThread m;
    std::ifstream schedstat(task + "/schedstat");
    double on_cpu_ns = 0.0;
    if (schedstat >> on_cpu_ns) m.on_cpu_s = on_cpu_ns / 1e9;
    std::ifstream status(task + "/status");
    const std::string key = "voluntary_ctxt_switches:";
    for (std::string line; std::getline(status, line);)
        if (line.rfind(key, 0) == 0) m.sleeps = std::stol(line.substr(key.size()));
    return m;
}
}  // namespace

// --spin-us changes how the server waits for a round's commands, never what the trial does.
TEST(Scenario, SpinningForTheCommandsGivesTheSameTrial) {
    Scene s;
    const std::string world = s.write_world("w.yaml", two_robots_two_pucks_world(40));
    json results[2];
    for (int run = 0; run < 2; ++run) {
        const std::string file = "r" + std::to_string(run) + ".json";
        auto args = server_args(s, world, file);
        if (run == 1) args.insert(args.end(), {"--spin-us", "500"});
        Process server(args, s.log());
        // On data lanes: a server spins only for commands it reads itself.
        Process a(robot_args(s, "robot0", {"--mode", "wander", "--turn", "0.2", "--data-lane", "0"}), s.log());
        Process b(robot_args(s, "robot1", {"--mode", "wander", "--turn", "-0.3", "--data-lane", "1"}), s.log());
        ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
        results[run] = s.results(file);
    }
    EXPECT_EQ(results[1]["steps"], 400);
    EXPECT_EQ(results[0]["state_hash"], results[1]["state_hash"]);
    EXPECT_EQ(results[0]["robots"], results[1]["robots"]);
}

// The spin is a bound, not a busy wait: a robot that takes 5 ms to answer finds the server asleep for
// most of each round, not holding a core for the whole trial. And a robot off the lanes, whose commands
// come through LCM's receive thread, finds it asleep however long the spin asked for.
TEST(Scenario, ASpinningServerSleepsThroughASlowRobotsRound) {
    Scene s;
    const std::string world = s.write_world("w.yaml", one_robot_world(200));
    struct Case {
        const char* spin_us;
        std::vector<std::string> lane;
    };
    for (const Case& c : {Case{"200", {"--data-lane", "0"}}, Case{"100000", {}}}) {
        SCOPED_TRACE(std::string("--spin-us ") + c.spin_us + (c.lane.empty() ? ", no lane" : ", on a lane"));
        const std::string file = std::string("r") + c.spin_us + ".json";
        auto args = server_args(s, world, file);
        args.insert(args.end(), {"--spin-us", c.spin_us});
        Process server(args, s.log());
        std::vector<std::string> robot{"--mode", "wander", "--slow-ms", "5"};
        robot.insert(robot.end(), c.lane.begin(), c.lane.end());
        Process slow(robot_args(s, "robot0", robot), s.log());
        std::this_thread::sleep_for(1s);  // attached and stepping
        const MainThread before = main_thread(server.pid());
        const auto wall_before = std::chrono::steady_clock::now();
        std::this_thread::sleep_for(2s);
        const MainThread after = main_thread(server.pid());
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_before).count();
        ASSERT_TRUE(server.running()) << s.log_text();
        ASSERT_GE(before.on_cpu_s, 0.0) << "no schedstat for " << server.pid();
        ASSERT_GE(before.sleeps, 0) << "no voluntary_ctxt_switches for " << server.pid();
        // About 200 µs of each 5 ms round and the steps themselves: a few % of the time on a core. And it goes
        // to sleep in every round: some 400 times in 2 s, fewer when a loaded machine makes the rounds longer.
        // A server that spins through the round is on a core 1.98-2.00 s of 2 (less when other processes
        // share the cores); on a lane it never sleeps (0 measured), off a lane it still does some 500 times,
        // waiting on LCM's receive thread. Neither figure grows with the load of other processes.
        const double on_cpu_s = after.on_cpu_s - before.on_cpu_s;
        EXPECT_LT(on_cpu_s, 0.6 * wall) << on_cpu_s << " s on a core in " << wall << " s";
        EXPECT_GE(after.sleeps - before.sleeps, 100) << "sleeps in " << wall << " s";
        server.kill(SIGTERM);
        EXPECT_EQ(server.wait_for(10s), 3) << s.log_text();
        EXPECT_GT(s.results(file)["steps"].get<int>(), 200) << "the robot was stepping through the window measured";
    }
}

TEST(Scenario, ASupervisorEventAppliesAtTheStepItNamesAndIsRecordedLikeAScriptedOne) {
    Scene s;
    const std::string world = s.write_world(
        "w.yaml", one_robot_world(600, "pucks: {list: [{x_m: 4, y_m: 4, colour: red}, {x_m: 4, y_m: 2, colour: blue}]}\n"));
    std::vector<std::string> args = server_args(s, world, "r.json");
    args.insert(args.end(), {"--pace", "100"});  // 1000 steps a second: time to send the event before step 300
    Process server(args, s.log());
    Process robot(robot_args(s, "robot0", {"--mode", "wander"}), s.log());
    lcm::LCM lcm(s.url());
    ASSERT_TRUE(lcm.good());
    struct Heard {
        std::vector<troupe_lcm::world_event_t> events;
        void event(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::world_event_t* m) { events.push_back(*m); }
    } heard;
    StatusWatch status(lcm);
    lcm.subscribe("TROUPE/EVENT", &Heard::event, &heard);
    status.wait_for_step(10);
    ASSERT_GT(status.trial_id(), 0);
    ASSERT_LT(status.step(), 250) << "the trial got too far before the event was sent";
    troupe_lcm::supervisor_cmd_t cmd{};
    cmd.trial_id = status.trial_id();
    cmd.action = troupe_lcm::supervisor_cmd_t::EVENT;
    cmd.event.header = {status.trial_id(), 300, ""};
    cmd.event.kind = troupe_lcm::world_event_t::PUCK_REMOVE;
    cmd.event.pucks = troupe_lcm::world_event_t::PUCKS_ALL;
    lcm.publish("TROUPE/SUPERVISOR", &cmd);
    cmd.event.kind = 99;  // no such event: refused and counted
    lcm.publish("TROUPE/SUPERVISOR", &cmd);
    for (int k = 0; k < 1500 && server.running(); ++k) lcm.handleTimeout(20);  // listening until the trial ends
    ASSERT_EQ(server.wait_for(30s), 0) << s.log_text();
    const json r = s.results("r.json");
    EXPECT_EQ(r["status"], "done") << "no puck left to forage";
    EXPECT_EQ(r["steps"], 301);
    ASSERT_EQ(r["events"].size(), 1u);
    EXPECT_EQ(r["events"][0]["step"], 300);
    EXPECT_EQ(r["events"][0]["event"], "puck_remove");
    EXPECT_EQ(r["events"][0]["source"], "supervisor");
    EXPECT_EQ(r["events"][0]["pucks"], json::array({0, 1}));
    EXPECT_EQ(r["counters"]["refused_events"], 1);
    ASSERT_EQ(heard.events.size(), 1u) << "announced on TROUPE/EVENT";
    EXPECT_TRUE(heard.events[0].applied);
    EXPECT_EQ(heard.events[0].header.step, 300);
}

// A supervisor's SET_POSE over LCM moves a robot and a puck at once; names that are neither a
// robot's nor exactly "puck:<index>" are refused and counted, and change nothing.
TEST(Scenario, ASupervisorMovesARobotAndAPuckAndRefusesANameThatIsNeither) {
    Scene s;
    const std::string world = s.write_world(
        "w.yaml", one_robot_world(600, "pucks: {list: [{x_m: 4, y_m: 4, colour: red}, {x_m: 4, y_m: 2, colour: blue}]}\n"));
    std::vector<std::string> args = server_args(s, world, "r.json");
    args.insert(args.end(), {"--pace", "100"});
    Process server(args, s.log());
    Process robot(robot_args(s, "robot0", {"--mode", "idle"}), s.log());
    lcm::LCM lcm(s.url());
    ASSERT_TRUE(lcm.good());
    StatusWatch status(lcm);
    status.wait_for_step(10);
    ASSERT_GT(status.trial_id(), 0);
    troupe_lcm::supervisor_cmd_t cmd{};
    cmd.trial_id = status.trial_id();
    cmd.action = troupe_lcm::supervisor_cmd_t::SET_POSE;
    auto set_pose = [&](const std::string& object, double x, double y, double yaw) {
        cmd.object = object;
        cmd.x_m = x;
        cmd.y_m = y;
        cmd.yaw_rad = yaw;
        lcm.publish("TROUPE/SUPERVISOR", &cmd);
    };
    set_pose("robot0", 2.5, 5.0, 0.5);
    set_pose("puck:1", 5.0, 5.0, 0.0);
    for (const char* neither : {"puck:1x", "puck: 0", "puck:-1", "puck:2", "robot9"}) set_pose(neither, 5.0, 1.0, 0.0);
    ASSERT_TRUE(status.wait_for_step(status.step() + 20)) << "the moves are applied before the trial ends";
    troupe_lcm::supervisor_cmd_t end{};
    end.trial_id = status.trial_id();
    end.action = troupe_lcm::supervisor_cmd_t::END_TRIAL;
    lcm.publish("TROUPE/SUPERVISOR", &end);
    ASSERT_EQ(server.wait_for(30s), 0) << s.log_text();
    const json r = s.results("r.json");
    EXPECT_EQ(r["status"], "ended");
    EXPECT_EQ(r["counters"]["refused_set_pose"], 5);
    EXPECT_NEAR(r["robots"][0]["x_m"].get<double>(), 2.5, 1e-6) << "an idle robot stays where it was put";
    EXPECT_NEAR(r["robots"][0]["y_m"].get<double>(), 5.0, 1e-6);
    EXPECT_NEAR(r["robots"][0]["yaw_rad"].get<double>(), 0.5, 1e-6);
    EXPECT_NEAR(r["pucks"][1]["x_m"].get<double>(), 5.0, 1e-6);
    EXPECT_NEAR(r["pucks"][1]["y_m"].get<double>(), 5.0, 1e-6);
    EXPECT_NEAR(r["pucks"][0]["x_m"].get<double>(), 4.0, 1e-6) << "no name moved puck 0";
    EXPECT_NEAR(r["pucks"][0]["y_m"].get<double>(), 4.0, 1e-6);
}
