// Scenario tests of the controllers: a real troupe-server on env1 and four
// real troupe-robot processes over real LCM, as a user would run them.
#include "hash.hpp"
#include "inprocess_trial.hpp"
#include "scenario.hpp"
#include "world_loader.hpp"

#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/robot_state_t.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

using nlohmann::json;
using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
using troupe::test::env1_with_limit;
using troupe::test::kEnv1;
using namespace std::chrono_literals;

namespace {

std::vector<std::string> server(const Scene& s, const std::string& world, const std::string& results, std::uint64_t seed = 3) {
    return {kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path(results), "--seed",
            std::to_string(seed), "--start-wait-ms", "5000"};
}

std::vector<std::string> robot(const Scene& s, const std::string& name, const std::string& algorithm, std::uint64_t seed = 3,
                               std::vector<std::string> extra = {}) {
    std::vector<std::string> a{kBin + "/troupe-robot", "--robot", name, "--algorithm", algorithm, "--lcm-url", s.url(),
                               "--seed", std::to_string(seed)};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

// Runs one trial of env1 with four robot processes; returns the results.
json run_trial(const Scene& s, const std::string& world, const std::string& algorithm, const std::string& results,
               std::uint64_t seed = 3, std::vector<std::string> robot_extra = {}) {
    Process srv(server(s, world, results, seed), s.log());
    std::vector<std::unique_ptr<Process>> robots;
    for (int i = 0; i < 4; ++i)
        robots.push_back(std::make_unique<Process>(robot(s, "robot" + std::to_string(i), algorithm, seed, robot_extra), s.log()));
    EXPECT_EQ(srv.wait_for(120s), 0) << s.log_text();
    for (auto& r : robots) EXPECT_EQ(r->wait_for(5s), 0) << "a robot should leave when the trial ends\n" << s.log_text();
    return s.results(results);
}

std::int64_t first_step_of(const json& r, const std::string& colour) {
    for (const auto& d : r["deposits"])
        if (d["colour"] == colour) return d["step"];
    return -1;
}

}  // namespace

TEST(RobotScenario, StandardForagesPucksHome) {
    Scene s;
    const json r = run_trial(s, env1_with_limit(s, 600), "standard", "r.json");
    EXPECT_TRUE(r["complete"].get<bool>());
    EXPECT_GE(r["deposits"].size(), 6u) << "four Standard robots bring several pucks home in 600 s";
    EXPECT_EQ(r["counters"]["detaches_deadline"], 0);
    EXPECT_EQ(r["counters"]["attaches"], 4);
}

TEST(RobotScenario, TimerBasedNeverDepositsAGreenBefore750NorABlueBefore1500) {
    Scene s;
    const json r = run_trial(s, env1_with_limit(s, 600), "timer", "r.json");
    ASSERT_TRUE(r["complete"].get<bool>());
    ASSERT_GE(r["deposits"].size(), 6u);
    for (const auto& d : r["deposits"]) {
        if (d["colour"] == "green") {
            EXPECT_GE(d["step"].get<int>(), 750) << d;
        }
        if (d["colour"] == "blue") {
            EXPECT_GE(d["step"].get<int>(), 1500) << d;
        }
    }
    EXPECT_GE(first_step_of(r, "green"), 0) << "some green should come home within 600 s";
}

TEST(RobotScenario, ProbabilisticWithPDropRedZeroNeverDropsARedOutsideHome) {
    Scene s;
    // Drops of green and blue made frequent, so the test also sees that drops happen.
    std::ofstream(s.path("params.yaml")) << "probabilistic: {p_drop: {red: 0.0, green: 0.2, blue: 0.2}}\n";
    lcm::LCM lcm(s.url());
    ASSERT_TRUE(lcm.good());
    std::map<std::int32_t, int> drops_outside_home;  // by carried colour
    struct Watch {
        std::map<std::int32_t, int>* drops;
        std::map<std::string, std::string> last;  // robot -> behaviour
        void on(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::robot_state_t* m) {
            // A drop decided by the network outside home, with a puck believed held.
            if (m->behaviour == "drop_puck" && last[m->header.robot] != "drop_puck" && !m->inside_home &&
                m->carried_color != 0)
                ++(*drops)[m->carried_color];
            last[m->header.robot] = m->behaviour;
        }
    } watch{&drops_outside_home, {}};
    lcm.subscribe("TROUPE/robot[0-9]/STATE", &Watch::on, &watch);
    std::atomic<bool> done{false};
    std::thread listener([&] { while (!done) lcm.handleTimeout(50); });
    const json r = run_trial(s, env1_with_limit(s, 400), "probabilistic", "r.json", 3, {"--params", s.path("params.yaml")});
    done = true;
    listener.join();
    EXPECT_TRUE(r["complete"].get<bool>());
    EXPECT_EQ(drops_outside_home[0xFF0000], 0);
    EXPECT_GT(drops_outside_home[0x00FF00] + drops_outside_home[0x0000FF], 0) << "greens and blues were dropped early";
}

TEST(RobotScenario, SameSeedTwiceGivesIdenticalResultsApartFromWallTime) {
    Scene s;
    const std::string world = env1_with_limit(s, 300);
    json a = run_trial(s, world, "probabilistic", "a.json", 11);
    json b = run_trial(s, world, "probabilistic", "b.json", 11);
    for (json* j : {&a, &b}) {
        j->erase("wall_time_s");
        j->erase("stepping_wall_time_s");
        (*j)["counters"].erase("resent");  // how often UDP lost (or delayed) a datagram is not part of the trial
        (*j)["counters"].erase("repeated");
    }
    EXPECT_EQ(a.dump(), b.dump());
    EXPECT_GT(a["deposits"].size(), 0u);
    const json c = run_trial(s, world, "probabilistic", "c.json", 12);
    EXPECT_NE(a["state_hash"], c["state_hash"]) << "another seed, another trial";
}

TEST(RobotScenario, AKilledRobotIsDetachedTheOthersFinishAndItReattaches) {
    Scene s;
    // env1 without pucks runs to its time limit, so the trial is still going
    // whenever the restarted robot comes back, however loaded the machine.
    std::string text = s.text_of_file(kEnv1);
    text.erase(text.find("pucks:"), text.find("robots:") - text.find("pucks:"));
    text.replace(text.find("time_limit_s: "), text.find('\n', text.find("time_limit_s: ")) - text.find("time_limit_s: "),
                 "time_limit_s: 3000");
    const std::string world = s.write_world("empty_env1.yaml", text);
    Process srv(server(s, world, "r.json"), s.log());
    std::vector<std::unique_ptr<Process>> robots;
    for (int i = 0; i < 4; ++i)
        robots.push_back(std::make_unique<Process>(robot(s, "robot" + std::to_string(i), "standard"), s.log()));
    ASSERT_TRUE(s.wait_for_log("robot robot0 attached", 10s)) << s.log_text();
    std::this_thread::sleep_for(500ms);
    robots[2]->kill(SIGKILL);
    EXPECT_GE(robots[2]->wait_for(2s), 128);
    ASSERT_TRUE(s.wait_for_log("robot robot2 detached", 5s)) << "detached after the 1 s deadline\n" << s.log_text();
    Process again(robot(s, "robot2", "standard"), s.log());
    ASSERT_EQ(srv.wait_for(120s), 0) << s.log_text();
    EXPECT_EQ(again.wait_for(5s), 0);
    const json r = s.results("r.json");
    EXPECT_TRUE(r["complete"].get<bool>());
    EXPECT_EQ(r["robot_detaches"]["robot2"], 1) << s.log_text();
    EXPECT_EQ(r["counters"]["attaches"], 5) << s.log_text();
    EXPECT_EQ(r["steps"].get<int>(), 30000);
    EXPECT_EQ(r["end_reason"], "time_limit");
    EXPECT_EQ(r["status"], "truncated");
}

TEST(RobotScenario, StoppingTheServerMakesEveryRobotExitWithin2Seconds) {
    Scene s;
    Process srv(server(s, env1_with_limit(s, 1800), "r.json"), s.log());
    std::vector<std::unique_ptr<Process>> robots;
    for (int i = 0; i < 4; ++i)
        robots.push_back(std::make_unique<Process>(robot(s, "robot" + std::to_string(i), "timer"), s.log()));
    std::this_thread::sleep_for(1500ms);
    srv.kill(SIGKILL);  // no goodbye: the robots must notice the silence
    ASSERT_GE(srv.wait_for(2s), 128);
    const auto t0 = std::chrono::steady_clock::now();
    for (auto& r : robots) EXPECT_GE(r->wait_for(3s), 0) << s.log_text();
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 2500ms);
}

TEST(RobotScenario, OverLcmAndInProcessTheSameSeedGivesTheSameTrial) {
    // The client-server path adds processes and sockets, never a difference:
    // the same world, seed and controllers in one process end in the same state.
    Scene s;
    const std::string world = env1_with_limit(s, 300);
    const json r = run_trial(s, world, "timer", "r.json", 21);
    troupe::InProcessTrial trial(troupe::load_world_file(world), "timer", 21);
    trial.run();
    EXPECT_EQ(r["state_hash"], troupe::hex16(trial.sim().state_hash()));
    EXPECT_EQ(r["steps"], trial.sim().step_index());
    EXPECT_DOUBLE_EQ(r["util_final"].get<double>(), trial.sim().metric().util_final());
}

TEST(RobotScenario, TrialsThatOnceFrozeInAJamBringEveryPuckHomeOverLcm) {
    // Four of the trials of the study's experiment (base seed 2007) that stopped
    // depositing for good under the literal reading of Obstacle Detected
    // (docs/CONTROLLERS.md, "The jam"), run as a user would: to the end.
    Scene s;
    const std::string worlds = std::string(TROUPE_SOURCE_DIR) + "/worlds/";
    const struct { const char* world; const char* algorithm; std::uint64_t seed; } jams[] = {
        {"env1.yaml", "standard", 5479367222201256685ULL},
        {"env1.yaml", "timer", 8171893902473673097ULL},
        {"env2.yaml", "timer", 203503636578616054ULL},
        {"env3.yaml", "standard", 772644709974870529ULL},
    };
    for (const auto& j : jams) {
        const std::string name = std::string(j.world) + "-" + j.algorithm + ".json";
        const json r = run_trial(s, worlds + j.world, j.algorithm, name, j.seed);
        EXPECT_EQ(r["status"], "done") << name;
        EXPECT_FALSE(r["longest_without_deposit"]["flagged"].get<bool>())
            << name << ": " << r["longest_without_deposit"]["s"] << " s without a deposit";
        int home = 0;
        for (const auto& p : r["pucks"]) home += p["status"] == "home";
        EXPECT_EQ(home, 24) << name;
    }
}
