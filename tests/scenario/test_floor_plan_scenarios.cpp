// The shipped building (worlds/building.yaml: a floor-plan image, 64 robots)
// as a user runs it: `troupe-run trial --record` with a troupe-server and
// troupe-robot processes over real LCM in lock-step, and the same trial in
// process. Both end in the same state; the recording's GEOMETRY carries the
// plan's wall rectangles, the ones the loader's plan merges to; a still
// renders from the recording.
#include "scenario.hpp"

#include "floor_plan.hpp"
#include "world_loader.hpp"

#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/world_geometry_t.hpp>

#include <gtest/gtest.h>

#include <filesystem>

using nlohmann::json;
using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
using namespace std::chrono_literals;

namespace {

troupe_lcm::world_geometry_t first_geometry(const std::string& path) {
    troupe_lcm::world_geometry_t g{};
    lcm::LogFile log(path, "r");
    EXPECT_TRUE(log.good()) << path;
    while (log.good()) {
        const lcm::LogEvent* e = log.readNextEvent();
        if (e == nullptr) break;
        if (e->channel == "TROUPE/GEOMETRY" && g.decode(e->data, 0, static_cast<int>(e->datalen)) > 0) break;
    }
    return g;
}

}  // namespace

TEST(FloorPlanScenario, TheBuildingIsTheSameTrialOverLcmAndInProcessAndItsRecordingCarriesThePlan) {
    Scene s;
    const std::string world = std::string(TROUPE_SOURCE_DIR) + "/worlds/building.yaml";
    json results[2];
    const char* engines[] = {"lcm", "inprocess"};
    for (int k = 0; k < 2; ++k) {
        Process p({kBin + "/troupe-run", "--no-plots", "trial", world, "--engine", engines[k], "--algorithm", "timer", "--seed", "4",
                   "--time-limit-s", "40", "--record", "--out", s.path(engines[k]), "--lcm-url", s.url()},
                  s.log());
        ASSERT_EQ(p.wait_for(110s), 0) << s.log_text();
        std::ifstream in(s.path(std::string(engines[k]) + "/results.json"));
        results[k] = json::parse(in);
    }
    EXPECT_EQ(results[0]["steps"], 400);
    EXPECT_EQ(results[0]["team_size"], 64);
    EXPECT_EQ(results[0]["state_hash"], results[1]["state_hash"]);
    EXPECT_EQ(results[0]["steps"], results[1]["steps"]);
    EXPECT_EQ(results[0]["deposits"], results[1]["deposits"]);

    const troupe::WorldDef w = troupe::load_world_file(world);
    ASSERT_TRUE(w.floor_plan.has_value());
    const auto rects = troupe::merge_occupied(*w.floor_plan);
    for (const char* engine : engines) {
        const troupe_lcm::world_geometry_t g = first_geometry(s.path(std::string(engine) + "/trial.lcmlog"));
        EXPECT_DOUBLE_EQ(g.arena_width_m, 50.0) << engine << ": the arena is the plan's extent";
        EXPECT_DOUBLE_EQ(g.arena_height_m, 40.0) << engine;
        ASSERT_EQ(g.floor_plan_rects_count, static_cast<int>(rects.size())) << engine;
        ASSERT_GT(g.floor_plan_rects_count, 20) << engine;
        for (std::size_t i = 0; i < rects.size(); ++i) {
            const troupe::RectDef r = troupe::world_rect(*w.floor_plan, rects[i]);
            EXPECT_EQ(g.floor_plan_x_min_m[i], static_cast<float>(r.x_min_m));
            EXPECT_EQ(g.floor_plan_y_max_m[i], static_cast<float>(r.y_max_m));
        }
    }

#ifdef TROUPE_HAVE_VIEW
    Process render({kBin + "/troupe-view", "render", s.path("lcm/trial.lcmlog"), "--out", s.path("still.png"), "--from", "30"},
                   s.log());
    ASSERT_EQ(render.wait_for(60s), 0) << s.log_text();
    EXPECT_GT(std::filesystem::file_size(s.path("still.png")), 1000u);
#endif
}
