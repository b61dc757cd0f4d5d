// The shipped arena with obstacles, movable objects and a second home
// (worlds/obstacles.yaml) over real LCM: troupe-server and a troupe-robot
// process per robot, lock-step, end in exactly the state of the same trial in
// process (state hash, deposits, where every object ended); every puck comes
// home, some to the second home, and the robots pushed a crate.
#include "scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>

using nlohmann::json;
using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
using namespace std::chrono_literals;

TEST(ObstaclesScenario, TheShippedObstaclesWorldIsTheSameTrialOverLcmAndInProcess) {
    Scene s;
    json results[2];
    const char* engines[] = {"lcm", "inprocess"};
    for (int k = 0; k < 2; ++k) {
        Process p({kBin + "/troupe-run", "trial", std::string(TROUPE_SOURCE_DIR) + "/worlds/obstacles.yaml",
                   "--engine", engines[k], "--algorithm", "timer", "--seed", "2",
                   "--out", s.path(engines[k]), "--lcm-url", s.url()},
                  s.log());
        ASSERT_EQ(p.wait_for(110s), 0) << s.log_text();
        std::ifstream in(s.path(std::string(engines[k]) + "/results.json"));
        results[k] = json::parse(in);
    }
    EXPECT_EQ(results[0]["state_hash"], results[1]["state_hash"]);
    EXPECT_EQ(results[0]["steps"], results[1]["steps"]);
    EXPECT_EQ(results[0]["deposits"], results[1]["deposits"]);
    EXPECT_EQ(results[0]["objects"], results[1]["objects"]);
    EXPECT_EQ(results[0]["end_reason"], "all_pucks_home");

    // The second home (x 7.25 to 8.75, y 0 to 1.5) took some of the pucks.
    int in_second_home = 0;
    for (const auto& p : results[0]["pucks"])
        if (p["status"] == "home" && p["x_m"].get<double>() >= 7.25 && p["y_m"].get<double>() <= 1.5) ++in_second_home;
    EXPECT_GT(in_second_home, 0);

    ASSERT_EQ(results[0]["objects"].size(), 5u);
    double farthest_m = 0.0;
    for (const auto& o : results[0]["objects"])
        farthest_m = std::max(farthest_m, std::hypot(o["x_m"].get<double>() - o["start"]["x_m"].get<double>(),
                                                     o["y_m"].get<double>() - o["start"]["y_m"].get<double>()));
    EXPECT_GT(farthest_m, 0.1) << "no robot pushed an object";
}
