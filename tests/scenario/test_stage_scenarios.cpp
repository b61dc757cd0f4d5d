// A Stage world with a floor-plan bitmap, obstacles, movable objects, pucks,
// a beacon and two homes (tests/worlds/stage/office.world) as a user runs
// it: `troupe-run trial office.world` with troupe-server and troupe-robot
// processes over real LCM, and the same trial in process. Both convert the
// .world in memory and end in the same state.
#include "scenario.hpp"

#include <gtest/gtest.h>

using nlohmann::json;
using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
using namespace std::chrono_literals;

TEST(StageScenario, TheOfficeWorldIsTheSameTrialOverLcmAndInProcess) {
    Scene s;
    const std::string world = std::string(TROUPE_SOURCE_DIR) + "/tests/worlds/stage/office.world";
    json results[2];
    const char* engines[] = {"lcm", "inprocess"};
    for (int k = 0; k < 2; ++k) {
        Process p({kBin + "/troupe-run", "--no-plots", "trial", world, "--engine", engines[k], "--algorithm", "standard", "--seed", "3",
                   "--time-limit-s", "30", "--out", s.path(engines[k]), "--lcm-url", s.url()},
                  s.log());
        ASSERT_EQ(p.wait_for(110s), 0) << s.log_text();
        std::ifstream in(s.path(std::string(engines[k]) + "/results.json"));
        results[k] = json::parse(in);
    }
    EXPECT_EQ(results[0]["team_size"], 2);
    EXPECT_EQ(results[0]["steps"], 300);  // 30 s of Stage's default 100 ms step
    EXPECT_EQ(results[0]["state_hash"], results[1]["state_hash"]);
    EXPECT_EQ(results[0]["steps"], results[1]["steps"]);
    EXPECT_EQ(results[0]["deposits"], results[1]["deposits"]);
}
