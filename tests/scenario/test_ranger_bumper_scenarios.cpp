// A mixed team with rangers and bumpers over real LCM: the server encodes
// every ranger's and bumper's reading into robot_data_t, each robot process
// decodes it and avoids obstacles with it, and the trial ends in exactly the
// state of the same trial run in process.
#include "scenario.hpp"

#include <gtest/gtest.h>

using nlohmann::json;
using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
using namespace std::chrono_literals;

TEST(RangerBumperScenario, SmallRobotsWithoutALaserForageOverLcmAsInProcess) {
    Scene s;
    json results[2];
    const char* engines[] = {"lcm", "inprocess"};
    for (int k = 0; k < 2; ++k) {
        Process p({kBin + "/troupe-run", "trial", std::string(TROUPE_SOURCE_DIR) + "/tests/worlds/rangers_bumpers.yaml",
                   "--engine", engines[k], "--algorithm", "standard", "--seed", "1", "--time-limit-s", "900",
                   "--out", s.path(engines[k]), "--lcm-url", s.url()},
                  s.log());
        ASSERT_EQ(p.wait_for(120s), 0) << s.log_text();
        std::ifstream in(s.path(std::string(engines[k]) + "/results.json"));
        results[k] = troupe::test::trial_of(json::parse(in));
    }
    EXPECT_EQ(results[0].dump(1), results[1].dump(1));
    EXPECT_EQ(results[0]["end_reason"], "all_pucks_home");
    ASSERT_EQ(results[0]["robots"].size(), 4u);
    for (const auto& r : results[0]["robots"]) {
        EXPECT_GT(r["deposits"].get<int>(), 0) << r["name"];
        EXPECT_GT(r["behaviours"]["collision_avoidance"]["episodes"].get<int>(), 0) << r["name"] << " avoided nothing";
    }
}

// The shipped mixed team (worlds/mixed_team.yaml): two Pioneers with laser and
// sonar ring, two small robots with an infrared ring and a bumper, one team.
// Over LCM (a troupe-robot process each) it is the same trial as in process,
// to the final state hash, and every robot of both kinds brings pucks home.
TEST(MixedTeamScenario, TheShippedMixedTeamIsTheSameTrialOverLcmAndInProcess) {
    Scene s;
    json results[2];
    const char* engines[] = {"lcm", "inprocess"};
    for (int k = 0; k < 2; ++k) {
        Process p({kBin + "/troupe-run", "trial", std::string(TROUPE_SOURCE_DIR) + "/worlds/mixed_team.yaml",
                   "--engine", engines[k], "--algorithm", "timer", "--seed", "1",
                   "--out", s.path(engines[k]), "--lcm-url", s.url()},
                  s.log());
        ASSERT_EQ(p.wait_for(110s), 0) << s.log_text();
        std::ifstream in(s.path(std::string(engines[k]) + "/results.json"));
        results[k] = json::parse(in);
    }
    EXPECT_EQ(results[0]["state_hash"], results[1]["state_hash"]);
    EXPECT_EQ(results[0]["steps"], results[1]["steps"]);
    EXPECT_EQ(results[0]["deposits"], results[1]["deposits"]);
    EXPECT_EQ(results[0]["end_reason"], "all_pucks_home");
    ASSERT_EQ(results[0]["robots"].size(), 4u);
    for (const auto& r : results[0]["robots"]) EXPECT_GT(r["deposits"].get<int>(), 0) << r["name"];
}
