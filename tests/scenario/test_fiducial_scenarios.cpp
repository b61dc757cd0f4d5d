// Fiducial finders and beacons in whole trials, as a user runs them:
// `troupe-run trial --record` of a world whose robots carry a finder, once
// with server and robot processes over LCM and once in process. Each robot's
// DATA in the log reports beacons and robots by id at the range and bearing
// its GPS pose and the GEOMETRY's beacons give, and both engines report the
// same; a still renders from the log.
#include "scenario.hpp"

#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/robot_data_t.hpp>
#include <troupe_lcm/world_geometry_t.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
using namespace std::chrono_literals;

namespace {

const char* kWorld = R"(name: beacons
time_limit_s: 20
arena: {width_m: 6, height_m: 6}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}
walls: [{from: [3, 3.5], to: [3, 5.5]}]
pucks: {list: [{x_m: 4, y_m: 1, colour: red}, {x_m: 5, y_m: 5, colour: green}]}
robot_models:
  - name: scout
    devices:
      - {type: laser}
      - {type: blobfinder}
      - {type: gripper}
      - {type: fiducial, fov_deg: 360, max_range_m: 8}
robots:
  - {name: s0, model: scout, x_m: 2, y_m: 2, heading_deg: 0, fiducial_id: 100}
  - {name: s1, model: scout, x_m: 4.5, y_m: 3, heading_deg: 90}
  - {name: r2, x_m: 2, y_m: 4.5, heading_deg: 180}
beacons:
  - {id: 7, x_m: 0.5, y_m: 0.5}
  - {id: 8, x_m: 5.5, y_m: 5.5}
  - {id: 9, x_m: 1, y_m: 3}
)";

struct Recorded {
    troupe_lcm::world_geometry_t geometry{};
    std::map<std::pair<std::string, std::int64_t>, troupe_lcm::robot_data_t> data;  // (robot, step)
};

Recorded read_log(const std::string& path) {
    Recorded out;
    lcm::LogFile log(path, "r");
    EXPECT_TRUE(log.good()) << path;
    if (!log.good()) return out;
    for (const lcm::LogEvent* e = log.readNextEvent(); e != nullptr; e = log.readNextEvent()) {
        const std::string channel = e->channel;
        if (channel == "TROUPE/GEOMETRY") {
            out.geometry.decode(e->data, 0, static_cast<int>(e->datalen));
        } else if (channel.size() > 12 && channel.compare(channel.size() - 5, 5, "/DATA") == 0) {
            troupe_lcm::robot_data_t d{};
            if (d.decode(e->data, 0, static_cast<int>(e->datalen)) > 0) out.data[{d.header.robot, d.header.step}] = d;
        }
    }
    return out;
}

int run_trial(const Scene& s, const std::string& world, const std::string& engine, const std::string& out) {
    Process p({kBin + "/troupe-run", "trial", world, "--algorithm", "standard", "--seed", "3", "--engine", engine, "--record",
               "--lcm-url", s.url(), "--out", s.path(out)},
              s.log());
    return p.wait_for(120s);
}

}  // namespace

TEST(FiducialScenario, FindersReportBeaconsAndRobotsByIdAsTheirPosesGiveOverLcmAndInProcessAlike) {
    Scene s;
    const std::string world = s.write_world("beacons.yaml", kWorld);
    ASSERT_EQ(run_trial(s, world, "lcm", "lcm"), 0) << s.log_text();
    ASSERT_EQ(run_trial(s, world, "inprocess", "inprocess"), 0) << s.log_text();
    const Recorded lcm = read_log(s.path("lcm/trial.lcmlog"));
    const Recorded in = read_log(s.path("inprocess/trial.lcmlog"));

    ASSERT_EQ(lcm.geometry.beacons_count, 3);
    EXPECT_EQ(lcm.geometry.beacon_ids, (std::vector<std::int32_t>{7, 8, 9}));
    std::map<int, std::pair<double, double>> beacons;
    for (int i = 0; i < 3; ++i) beacons[lcm.geometry.beacon_ids[i]] = {lcm.geometry.beacon_x_m[i], lcm.geometry.beacon_y_m[i]};

    int beacons_checked = 0, robots_seen = 0, steps = 0;
    std::map<std::string, int> robot_ids_seen;
    for (const auto& [key, d] : lcm.data) {
        const auto& [robot, step] = key;
        if (robot == "r2") {  // the study's robot: no finder
            EXPECT_EQ(d.fiducials_count, 0);
            continue;
        }
        ASSERT_EQ(d.fiducials_count, 1) << robot << " step " << step;
        ++steps;
        for (const auto& it : d.fiducials[0].items) {
            EXPECT_GE(it.range_m, 0.0f);
            EXPECT_LE(it.range_m, 8.0f);
            EXPECT_LE(std::abs(it.bearing_rad), static_cast<float>(M_PI) + 1e-6f);
            if (it.kind == troupe_lcm::fiducial_item_t::KIND_BEACON) {
                ASSERT_TRUE(beacons.count(it.id)) << "no beacon " << it.id;
                // Exact sensing, finder at the body's centre: range and bearing from the GPS pose.
                const double dx = beacons[it.id].first - d.gps.x_m, dy = beacons[it.id].second - d.gps.y_m;
                EXPECT_NEAR(it.range_m, std::hypot(dx, dy), 1e-3) << robot << " step " << step;
                const double bearing = std::remainder(std::atan2(dy, dx) - d.gps.heading_rad, 2 * M_PI);
                EXPECT_NEAR(std::remainder(it.bearing_rad - bearing, 2 * M_PI), 0.0, 1e-3) << robot << " step " << step;
                EXPECT_EQ(it.orientation_rad, 0.0f);
                ++beacons_checked;
            } else {
                ++robots_seen;
                ++robot_ids_seen[robot + ":" + std::to_string(it.id)];
            }
        }
        // Nearest first.
        for (std::size_t i = 1; i < d.fiducials[0].items.size(); ++i)
            EXPECT_LE(d.fiducials[0].items[i - 1].range_m, d.fiducials[0].items[i].range_m);
        // The same readings in process.
        const auto twin = in.data.find(key);
        ASSERT_NE(twin, in.data.end()) << robot << " step " << step;
        ASSERT_EQ(twin->second.fiducials_count, 1);
        ASSERT_EQ(twin->second.fiducials[0].items_count, d.fiducials[0].items_count) << robot << " step " << step;
        for (int i = 0; i < d.fiducials[0].items_count; ++i) {
            EXPECT_EQ(twin->second.fiducials[0].items[i].id, d.fiducials[0].items[i].id);
            EXPECT_EQ(twin->second.fiducials[0].items[i].range_m, d.fiducials[0].items[i].range_m);
        }
    }
    EXPECT_GT(steps, 100);  // 2 finders, up to 200 steps each
    EXPECT_GT(beacons_checked, 150);
    EXPECT_GT(robots_seen, 50);
    // s0 reads s1 as 2 (index 1 + 1) and the study's robot as 3; s1 reads s0 as its fiducial_id, 100.
    EXPECT_GT(robot_ids_seen["s0:2"], 0);
    EXPECT_GT(robot_ids_seen["s0:3"], 0);
    EXPECT_GT(robot_ids_seen["s1:100"], 0);
    EXPECT_EQ(robot_ids_seen["s0:100"], 0);  // never itself
    EXPECT_EQ(robot_ids_seen["s1:2"], 0);

#ifdef TROUPE_HAVE_VIEW
    Process render({kBin + "/troupe-view", "render", s.path("lcm/trial.lcmlog"), "--out", s.path("still.png"), "--from", "5"},
                   s.log());
    ASSERT_EQ(render.wait_for(60s), 0) << s.log_text();
    EXPECT_GT(std::filesystem::file_size(s.path("still.png")), 1000u);
#endif
}
