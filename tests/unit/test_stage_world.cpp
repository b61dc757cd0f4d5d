// Stage world files (server/io/stage_world.cpp, docs/STAGE.md): the worlds of
// tests/worlds/stage are converted, checked in the YAML text, then loaded
// with troupe's loader and run: the floor plan's walls, obstacles, movable
// objects, pucks, beacons and homes where Stage puts them. Every error names
// the Stage file, line and word.
#include "floor_plan.hpp"
#include "inprocess_trial.hpp"
#include "simulation.hpp"
#include "stage_syntax.hpp"
#include "stage_world.hpp"
#include "world_loader.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <string>

namespace fs = std::filesystem;
using namespace troupe;

namespace {

const std::string kDir = std::string(TROUPE_SOURCE_DIR) + "/tests/worlds/stage";

bool has(const std::vector<std::string>& lines, const std::string& part) {
    for (const std::string& l : lines)
        if (l.find(part) != std::string::npos) return true;
    return false;
}

// A folder of its own for worlds written by a test.
struct TempDir {
    fs::path path;
    TempDir() {
        path = fs::temp_directory_path() / ("troupe-stage-" + std::to_string(::getpid()) + "-" +
                                            std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
    std::string write(const std::string& name, const std::string& text) const {
        const fs::path p = path / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p) << text;
        return p.string();
    }
};

// A room and a home: what every world needs, before what a test adds.
const std::string kRoom =
    "floorplan ( size [ 10 8 1 ] pose [ 0 0 0 0 ] )\n"
    "model ( name \"home\" pose [ -4 0 0 0 ] size [ 1 8 0.01 ] obstacle_return 0 )\n";

std::string error_of(const std::string& text, const std::string& name = "t.world") {
    try {
        convert_stage_world_text(text, name, fs::temp_directory_path().string());
    } catch (const WorldFileError& e) {
        return e.what();
    }
    return "";
}

void expect_error(const std::string& text, const std::string& where, const std::string& what) {
    const std::string msg = error_of(text);
    EXPECT_NE(msg.find(where), std::string::npos) << "message: " << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << "message: " << msg;
}

}  // namespace

TEST(StageWorld, TheArenaWorldLoadsWithItsRoomHomePucksBeaconAndRobots) {
    const WorldDef w = load_world_file(kDir + "/arena.world");
    EXPECT_EQ(w.name, "arena");
    EXPECT_DOUBLE_EQ(w.time_step_s, 0.05);    // interval_sim 50 (ms)
    EXPECT_DOUBLE_EQ(w.time_limit_s, 600.0);  // quit_time 600 (s)
    EXPECT_DOUBLE_EQ(w.arena.width_m, 10.0);
    EXPECT_DOUBLE_EQ(w.arena.height_m, 8.0);
    // Stage's origin is the floor plan's centre; troupe's is its lower-left corner: (x + 5, y + 4).
    EXPECT_DOUBLE_EQ(w.home.x_min_m, 0.0);
    EXPECT_DOUBLE_EQ(w.home.x_max_m, 1.5);
    EXPECT_DOUBLE_EQ(w.home.y_max_m, 8.0);
    ASSERT_EQ(w.pucks.size(), 4u);
    EXPECT_DOUBLE_EQ(w.pucks[0].x_m, 6.0);
    EXPECT_DOUBLE_EQ(w.pucks[0].y_m, 5.0);
    EXPECT_EQ(w.pucks[0].colour, Colour::Red);
    EXPECT_EQ(w.pucks[1].colour, Colour::Green);
    EXPECT_EQ(w.pucks[2].colour, Colour::Blue);
    EXPECT_EQ(w.pucks[3].colour, Colour::Red);  // "#ff0000"
    EXPECT_DOUBLE_EQ(w.puck_model.radius_m, 0.05);
    EXPECT_DOUBLE_EQ(w.puck_model.mass_kg, 0.2);
    ASSERT_EQ(w.beacons.size(), 1u);
    EXPECT_EQ(w.beacons[0].id, 7);
    EXPECT_NEAR(w.beacons[0].x_m, 9.9, 1e-12);
    EXPECT_DOUBLE_EQ(w.beacons[0].y_m, 6.0);
    ASSERT_EQ(w.robots.size(), 3u);
    EXPECT_EQ(w.robots[0].name, "p1");
    EXPECT_DOUBLE_EQ(w.robots[0].start.x_m, 8.0);
    EXPECT_DOUBLE_EQ(w.robots[0].start.y_m, 2.0);
    EXPECT_NEAR(std::abs(w.robots[0].start.yaw_rad), M_PI, 1e-12);
    EXPECT_EQ(w.robots[2].name, "s1");
    EXPECT_NEAR(w.robots[2].start.yaw_rad, M_PI / 2, 1e-12);
}

TEST(StageWorld, ADefineChainGivesEachRobotModelItsInheritedAndOverriddenBodyAndDevices) {
    const WorldDef w = load_world_file(kDir + "/arena.world");
    ASSERT_EQ(w.robot_models.size(), 3u);  // pioneer, pioneer with a rear laser, scout
    const RobotModel& pioneer = w.robot_models[0];
    EXPECT_EQ(pioneer.name, "pioneer");
    EXPECT_DOUBLE_EQ(pioneer.body.radius_m, 0.22);       // pioneer's size [0.44 0.38] overrides base's [0.4 0.4]
    EXPECT_DOUBLE_EQ(pioneer.body.mass_kg, 9.0);         // base's mass, inherited
    EXPECT_DOUBLE_EQ(pioneer.body.max_speed_mps, 0.5);   // base's velocity_bounds
    EXPECT_DOUBLE_EQ(pioneer.body.max_turn_rate_dps, 90.0);
    // The sonar ring: eight front transducers of one kind, two rear infrared cells of another.
    ASSERT_EQ(pioneer.devices.rangers.size(), 2u);
    const RangerDef& sonar = pioneer.devices.rangers[0];
    ASSERT_EQ(sonar.beams.size(), 8u);
    EXPECT_DOUBLE_EQ(sonar.fov_deg, 15.0);
    EXPECT_DOUBLE_EQ(sonar.max_range_m, 5.0);
    EXPECT_DOUBLE_EQ(sonar.beams[0].x_m, 0.075);
    EXPECT_DOUBLE_EQ(sonar.beams[0].y_m, 0.13);
    EXPECT_DOUBLE_EQ(sonar.beams[0].yaw_deg, 90.0);
    const RangerDef& ir = pioneer.devices.rangers[1];
    ASSERT_EQ(ir.beams.size(), 2u);
    EXPECT_DOUBLE_EQ(ir.fov_deg, 20.0);
    EXPECT_DOUBLE_EQ(ir.min_range_m, 0.02);
    EXPECT_DOUBLE_EQ(ir.max_range_m, 0.4);
    EXPECT_NEAR(ir.noise_sd_m, 0.01, 1e-12);  // Stage's noise [variance ...]: sd = sqrt(0.0001)
    // The scanner: a ranger whose sensor has 181 samples is the laser, at the scanner's pose.
    ASSERT_TRUE(pioneer.devices.laser.has_value());
    EXPECT_EQ(pioneer.devices.laser->samples, 181);
    EXPECT_DOUBLE_EQ(pioneer.devices.laser->fov_deg, 180.0);
    EXPECT_DOUBLE_EQ(pioneer.devices.laser->max_range_m, 8.0);
    EXPECT_DOUBLE_EQ(pioneer.devices.laser->mount.x_m, 0.05);
    EXPECT_TRUE(pioneer.devices.gripper.has_value());
    ASSERT_TRUE(pioneer.devices.blobfinder.has_value());
    EXPECT_DOUBLE_EQ(pioneer.devices.blobfinder->fov_deg, 50.0);
    EXPECT_DOUBLE_EQ(pioneer.devices.blobfinder->max_range_m, 3.0);
    EXPECT_EQ(pioneer.devices.blobfinder->image_width_px, 160);
    EXPECT_EQ(pioneer.devices.blobfinder->image_height_px, 120);

    // p2 adds a rear scanner: a model of its own, whose second laser-like sensor is a ranger of 181 rays.
    const RobotModel& rear = w.robot_models[1];
    EXPECT_EQ(rear.name, "pioneer_2");
    EXPECT_EQ(w.robots[1].model, w.model_index("pioneer_2"));
    ASSERT_EQ(rear.devices.rangers.size(), 3u);
    const RangerDef& back = rear.devices.rangers[2];
    ASSERT_EQ(back.beams.size(), 181u);
    EXPECT_DOUBLE_EQ(back.fov_deg, 0.0);
    EXPECT_DOUBLE_EQ(back.mount.yaw_deg, 180.0);
    EXPECT_DOUBLE_EQ(back.mount.x_m, -0.1);
    EXPECT_DOUBLE_EQ(back.beams.front().yaw_deg, -90.0);
    EXPECT_DOUBLE_EQ(back.beams.back().yaw_deg, 90.0);

    const RobotModel& scout = w.robot_models[2];
    EXPECT_EQ(scout.name, "scout");
    EXPECT_DOUBLE_EQ(scout.body.radius_m, 0.2);          // base's size
    EXPECT_DOUBLE_EQ(scout.body.max_speed_mps, 0.3);     // its own velocity_bounds
    EXPECT_DOUBLE_EQ(scout.body.max_turn_rate_dps, 120.0);
    ASSERT_EQ(scout.devices.fiducials.size(), 1u);
    EXPECT_DOUBLE_EQ(scout.devices.fiducials[0].max_range_m, 4.0);
    EXPECT_DOUBLE_EQ(scout.devices.fiducials[0].fov_deg, 120.0);
    EXPECT_DOUBLE_EQ(scout.devices.fiducials[0].mount.x_m, 0.1);
    EXPECT_FALSE(scout.devices.laser.has_value());
}

TEST(StageWorld, TheArenaWorldRunsAShortTrialInWhichRobotsMoveAndSense) {
    const WorldDef w = load_world_file(kDir + "/arena.world");
    InProcessTrial trial(w, "standard", 3);
    for (int k = 0; k < 100; ++k) trial.step();
    EXPECT_NEAR(trial.trial().sim().sim_time_s(), 100 * 0.05, 1e-9);
    double moved = 0;
    for (int r = 0; r < 3; ++r) {
        const Pose2 p = trial.trial().sim().robot_pose(r);
        moved = std::max(moved, std::hypot(p.x_m - w.robots[static_cast<std::size_t>(r)].start.x_m,
                                           p.y_m - w.robots[static_cast<std::size_t>(r)].start.y_m));
    }
    EXPECT_GT(moved, 0.2);  // 5 s of the standard controller: someone went somewhere
}

TEST(StageWorld, WhatOnlyDrawsIsAWarningNamingFileAndLine) {
    const StageConversion c = convert_stage_world_file(kDir + "/arena.world");
    EXPECT_TRUE(has(c.warnings, "arena.world:8: warning: 'resolution'"));
    EXPECT_TRUE(has(c.warnings, "arena.world:9: warning: 'speedup'"));
    EXPECT_TRUE(has(c.warnings, "arena.world:11: warning: 'window': the GUI window draws only"));
    EXPECT_TRUE(has(c.warnings, "arena.world:22: warning: 'gui_grid': draws only"));
    EXPECT_TRUE(has(c.warnings, "pioneer_parts.inc:48: warning: 'gui_nose': draws only"));
    EXPECT_TRUE(has(c.warnings, "pioneer_parts.inc:8: warning: 'size': draws only"));
    EXPECT_TRUE(has(c.warnings, "pioneer_parts.inc:63: warning: 'colors'"));
    EXPECT_TRUE(has(c.warnings, "pioneer_parts.inc:70: warning: 'block': troupe's robot is a disc of radius 0.2 m"));
    EXPECT_TRUE(has(c.warnings, "arena.world:42: warning: 'tag7': blocks nothing"));
    EXPECT_TRUE(has(c.warnings, "arena.world:44: warning: 'p1': fiducial_return 1 is not one robot's own"));
    for (const std::string& w : c.warnings) EXPECT_NE(w.find(": warning: "), std::string::npos) << w;
}

TEST(StageWorld, TheOfficeWorldGivesAFloorPlanObstaclesObjectsAndHomes) {
    StageConvertOptions options;
    options.image_base_dir = kDir;  // as if written next to the .world
    const StageConversion c = convert_stage_world_file(kDir + "/office.world", options);
    const YAML::Node y = YAML::Load(c.yaml);
    EXPECT_EQ(y["floor_plan"]["image"].as<std::string>(), "plans/office.pgm");
    EXPECT_DOUBLE_EQ(y["floor_plan"]["size_m"][0].as<double>(), 12.0);
    EXPECT_DOUBLE_EQ(y["floor_plan"]["size_m"][1].as<double>(), 9.0);
    EXPECT_FALSE(y["floor_plan"]["origin_m"].IsDefined());  // the plan spans the arena: [0, 0]
    EXPECT_DOUBLE_EQ(y["arena"]["width_m"].as<double>(), 12.0);
    // The home and a second home turned by 90 degrees (its size [1 2] spans 2 m in x).
    EXPECT_DOUBLE_EQ(y["home"]["x_max_m"].as<double>(), 3.0);
    ASSERT_EQ(y["homes"].size(), 1u);
    EXPECT_DOUBLE_EQ(y["homes"][0]["x_min_m"].as<double>(), 9.0);
    EXPECT_DOUBLE_EQ(y["homes"][0]["x_max_m"].as<double>(), 11.0);
    EXPECT_DOUBLE_EQ(y["homes"][0]["y_min_m"].as<double>(), 6.5);
    EXPECT_DOUBLE_EQ(y["homes"][0]["y_max_m"].as<double>(), 7.5);
    // The desk: a 1.2 x 0.6 box turned 30 degrees about (4, 5.5).
    ASSERT_EQ(y["obstacles"].size(), 2u);
    const YAML::Node desk = y["obstacles"][0]["polygon"];
    ASSERT_EQ(desk.size(), 4u);
    const double c30 = std::cos(M_PI / 6), s30 = std::sin(M_PI / 6);
    EXPECT_NEAR(desk[0][0].as<double>(), 4 - 0.6 * c30 + 0.3 * s30, 1e-8);
    EXPECT_NEAR(desk[0][1].as<double>(), 5.5 - 0.6 * s30 - 0.3 * c30, 1e-8);
    // The pillar: a hexagon block scaled, as Stage scales blocks, to fill its size [0.4 0.4].
    const YAML::Node pillar = y["obstacles"][1]["polygon"];
    ASSERT_EQ(pillar.size(), 6u);
    EXPECT_NEAR(pillar[0][0].as<double>(), 3.2, 1e-9);
    EXPECT_NEAR(pillar[0][1].as<double>(), 7.0, 1e-9);
    EXPECT_NEAR(pillar[1][1].as<double>(), 7.2, 1e-9);
    // Movable things: a model with a mass. One kind per define; a plain model is "object".
    ASSERT_EQ(y["object_kinds"].size(), 2u);
    const YAML::Node crate = y["object_kinds"][0];
    EXPECT_EQ(crate["name"].as<std::string>(), "crate");
    EXPECT_EQ(crate["shape"].as<std::string>(), "box");
    EXPECT_DOUBLE_EQ(crate["size_m"][0].as<double>(), 0.5);
    EXPECT_DOUBLE_EQ(crate["size_m"][1].as<double>(), 0.4);
    EXPECT_DOUBLE_EQ(crate["mass_kg"].as<double>(), 5.0);
    EXPECT_DOUBLE_EQ(crate["friction"].as<double>(), 0.4);
    EXPECT_EQ(crate["colour"].as<unsigned>(), 0xFFA500u);  // X11 "orange"
    const YAML::Node barrel = y["object_kinds"][1];
    EXPECT_EQ(barrel["name"].as<std::string>(), "object");
    EXPECT_FALSE(barrel["colour"].IsDefined());  // blob_return 0: blobfinders do not see it
    ASSERT_EQ(y["objects"].size(), 3u);
    EXPECT_EQ(y["objects"][0]["kind"].as<std::string>(), "crate");
    EXPECT_DOUBLE_EQ(y["objects"][0]["heading_deg"].as<double>(), 45.0);
    EXPECT_EQ(y["objects"][2]["kind"].as<std::string>(), "object");
    EXPECT_DOUBLE_EQ(y["objects"][2]["x_m"].as<double>(), 4.0);
    ASSERT_EQ(y["pucks"]["list"].size(), 2u);
    ASSERT_EQ(y["beacons"].size(), 1u);
    EXPECT_EQ(y["beacons"][0]["id"].as<int>(), 3);
    EXPECT_TRUE(has(c.warnings, "office.world:55: warning: 'tag3': blocks nothing (obstacle_return 0): a beacon fiducial finders see stands for it"));
    ASSERT_EQ(y["robots"].size(), 2u);
    // In memory (no folder given) the image is an absolute path, so a copy of the YAML elsewhere still finds it.
    const YAML::Node in_memory = YAML::Load(convert_stage_world_file(kDir + "/office.world").yaml);
    EXPECT_TRUE(fs::path(in_memory["floor_plan"]["image"].as<std::string>()).is_absolute());
    EXPECT_TRUE(fs::exists(in_memory["floor_plan"]["image"].as<std::string>()));
}

// Stage centres the 12 x 9 m plan on its pose (6, 4.5): its pixels span x 0..12, y 0..9, and troupe's
// frame is Stage's. The ring wall is 1 m thick, the partition fills x 6..7, y 3..7.
TEST(StageWorld, TheOfficeWorldLoadsWithItsPlanObstaclesObjectsPucksBeaconAndHomes) {
    const WorldDef w = load_world_file(kDir + "/office.world");
    ASSERT_TRUE(w.floor_plan.has_value());
    EXPECT_DOUBLE_EQ(w.arena.width_m, 12.0);
    EXPECT_DOUBLE_EQ(w.arena.height_m, 9.0);
    EXPECT_EQ(w.floor_plan->width_px, 12);
    EXPECT_EQ(w.floor_plan->height_px, 9);
    EXPECT_TRUE(disc_meets_plan(*w.floor_plan, {6.5, 5.0}, 0.01));   // the partition
    EXPECT_TRUE(disc_meets_plan(*w.floor_plan, {0.5, 4.0}, 0.01));   // the west wall
    EXPECT_FALSE(disc_meets_plan(*w.floor_plan, {6.5, 2.0}, 0.4));   // the way round the partition's south end
    EXPECT_DOUBLE_EQ(w.home.x_min_m, 1.0);
    ASSERT_EQ(w.homes.size(), 1u);
    EXPECT_TRUE(w.in_a_home(10.0, 7.0));  // the dock
    ASSERT_EQ(w.obstacles.size(), 2u);
    double desk_x = 0, desk_y = 0;
    for (const Vec2& v : w.obstacles[0].vertices) desk_x += v.x() / 4, desk_y += v.y() / 4;
    EXPECT_NEAR(desk_x, 4.0, 1e-9);
    EXPECT_NEAR(desk_y, 5.5, 1e-9);
    ASSERT_EQ(w.objects.size(), 3u);
    EXPECT_DOUBLE_EQ(w.objects[0].start.x_m, 8.0);
    EXPECT_NEAR(w.objects[0].start.yaw_rad, M_PI / 4, 1e-12);
    EXPECT_DOUBLE_EQ(w.objects[2].start.x_m, 4.0);
    EXPECT_EQ(w.object_kinds[static_cast<std::size_t>(w.objects[2].kind)].name, "object");
    ASSERT_EQ(w.pucks.size(), 2u);
    EXPECT_DOUBLE_EQ(w.pucks[1].x_m, 5.5);
    ASSERT_EQ(w.beacons.size(), 1u);
    EXPECT_EQ(w.beacons[0].id, 3);
    EXPECT_DOUBLE_EQ(w.beacons[0].x_m, 10.95);
    ASSERT_EQ(w.robots.size(), 2u);
    const Simulation sim(w, 1);
    EXPECT_EQ(sim.object_count(), 3);
    EXPECT_EQ(sim.puck_count(), 2);
}

TEST(StageWorld, InTheOfficeTheLaserSeesThePlansWallsAndACrateWhereStagePutsThem) {
    const WorldDef w = load_world_file(kDir + "/office.world");
    Simulation sim(w, 1);
    sim.step();
    // p1 at (10, 4) faces west; its laser sits 0.05 m ahead, at (9.95, 4).
    const LaserScan& p1 = sim.readings(0).laser;
    ASSERT_EQ(p1.ranges_m.size(), 181u);
    EXPECT_NEAR(p1.ranges_m[90], 9.95 - 7.0, 1e-3);  // the partition's east face
    EXPECT_NEAR(p1.ranges_m[0], 8.0 - 4.0, 1e-3);    // to its right (north): the ring's inner face at y = 8
    EXPECT_NEAR(p1.ranges_m[180], 4.0 - 1.0, 1e-3);  // to its left (south): at y = 1
    // p2 at (9.5, 2) faces the crate at (8, 2), a 0.5 x 0.4 box turned 45 degrees: y = 2 meets its
    // long south side (y = -0.2 in the box's frame) where x = 0.2 there, at 8 + 0.2 * sqrt(2).
    const double face_x = 8.0 + 0.2 * std::sqrt(2.0);
    EXPECT_NEAR(sim.readings(1).laser.ranges_m[90], 9.45 - face_x, 2e-3);
}

TEST(StageWorld, InTheOfficeARobotPushesACrateAndThePartitionStopsTheOther) {
    const WorldDef w = load_world_file(kDir + "/office.world");
    Simulation sim(w, 1);
    RobotCommand ahead;
    ahead.forward_mps = 0.3;
    for (int k = 0; k < 120; ++k) {
        for (int r = 0; r < 2; ++r) sim.set_command(r, ahead);
        sim.step();
    }
    const Pose2 p1 = sim.robot_pose(0), crate = sim.object_pose(0);
    EXPECT_GT(p1.x_m, 7.0 + 0.22 - 0.02);  // at the partition's east face, not through it
    EXPECT_LT(p1.x_m, 7.5);
    EXPECT_LT(crate.x_m, 7.0);  // p2 drove 3.6 m west into it from 1 m away
    EXPECT_NEAR(sim.object_pose(1).x_m, 9.0, 1e-9);  // the other crate: nobody touched it
}

TEST(StageWorld, APlanCentredOnTheOriginIsReadNextToTheWorldAndShiftedAsStageCentresIt) {
    TempDir dir;
    // 4 x 4 pixels of 2 m: a ring wall round Stage's x, y -2..2.
    dir.write("maps/ring.pgm", "P2\n4 4\n255\n0 0 0 0\n0 255 255 0\n0 255 255 0\n0 0 0 0\n");
    const std::string path = dir.write("sub/ring.world", "include \"" + kDir + "/pioneer_parts.inc\"\n"
                                                         "floorplan ( bitmap \"../maps/ring.pgm\" size [ 8 8 1 ] pose [ 0 0 0 0 ] )\n"
                                                         "model ( name \"home\" pose [ -1 1 0 0 ] size [ 1 1 0.01 ] obstacle_return 0 )\n"
                                                         "pioneer ( name \"r\" pose [ 0.5 -1 0 0 ] )\n");
    const WorldDef w = load_world_file(path);
    EXPECT_DOUBLE_EQ(w.robots[0].start.x_m, 4.5);  // Stage's (x, y) is troupe's (x + 4, y + 4)
    EXPECT_DOUBLE_EQ(w.robots[0].start.y_m, 3.0);
    Simulation sim(w, 1);
    sim.step();
    const LaserScan& scan = sim.readings(0).laser;
    ASSERT_EQ(scan.ranges_m.size(), 181u);
    EXPECT_NEAR(scan.ranges_m[90], 2.0 - 0.55, 1e-3);  // east: the wall's face at Stage x = 2, from the laser at x = 0.55
    EXPECT_NEAR(scan.ranges_m[0], 1.0, 1e-3);          // south: its face at y = -2
    EXPECT_NEAR(scan.ranges_m[180], 3.0, 1e-3);        // north: at y = 2
}

TEST(StageWorld, TheOfficeWorldRunsAFewHundredStepsOfTheStandardController) {
    const WorldDef w = load_world_file(kDir + "/office.world");
    InProcessTrial trial(w, "standard", 5);
    for (int k = 0; k < 300; ++k) trial.step();
    const Simulation& sim = trial.trial().sim();
    EXPECT_NEAR(sim.sim_time_s(), 300 * w.time_step_s, 1e-9);
    double moved = 0;
    for (int r = 0; r < 2; ++r) {
        const Pose2 p = sim.robot_pose(r);
        moved = std::max(moved, std::hypot(p.x_m - w.robots[static_cast<std::size_t>(r)].start.x_m,
                                           p.y_m - w.robots[static_cast<std::size_t>(r)].start.y_m));
        EXPECT_FALSE(disc_meets_plan(*w.floor_plan, {p.x_m, p.y_m}, 0.2)) << "robot " << r << " in a wall";
    }
    EXPECT_GT(moved, 0.5);
    EXPECT_EQ(sim.object_count(), 3);
}

TEST(StageWorld, ColoursAreX11NamesGreyLevelsOrHex) {
    const auto colour_of = [](const std::string& name) {
        const std::string text = kRoom + "define crate model ( size [0.4 0.4 0.4] mass 3 )\ncrate ( pose [0 0 0 0] color \"" + name + "\" )\n";
        const YAML::Node y = YAML::Load(convert_stage_world_text(text, "c.world", ".").yaml);
        return y["object_kinds"][0]["colour"].as<unsigned>();
    };
    EXPECT_EQ(colour_of("red"), 0xFF0000u);
    EXPECT_EQ(colour_of("green"), 0x00FF00u);  // X11's green, not the web's
    EXPECT_EQ(colour_of("gray30"), 0x4D4D4Du);
    EXPECT_EQ(colour_of("grey50"), 0x7F7F7Fu);
    EXPECT_EQ(colour_of("dark green"), 0x006400u);
    EXPECT_EQ(colour_of("DarkGreen"), 0x006400u);
    EXPECT_EQ(colour_of("#12aBef"), 0x12ABEFu);
    expect_error(kRoom + "model ( pose [0 0 0 0] mass 2 color \"blurple\" )\n", "t.world:3: 'blurple'", "is not a colour troupe knows");
    expect_error(kRoom + "model ( pose [0 0 0 0] mass 2 color \"random\" )\n", "t.world:3: 'color'", "differs on every run");
}

TEST(StageWorld, SyntaxCoversCommentsStringsTuplesNestedBlocksAndOverrides) {
    const StageDocument d = parse_stage_text(
        "# a comment\n"
        "define a model ( size [1 2 3] color \"red\" inner ( x 1 ) )   # trailing comment\n"
        "define b a ( color \"blue\" )\n"
        "b\n(\n  name \"one\"   size [4 5]\n)\n",
        "s.world", ".");
    ASSERT_EQ(d.world.children.size(), 1u);
    const StageEntity& e = d.world.children[0];
    EXPECT_EQ(e.type, "model");
    ASSERT_EQ(e.defines.size(), 2u);
    EXPECT_EQ(e.defines[0], "b");
    EXPECT_EQ(e.defines[1], "a");
    EXPECT_EQ(e.where.line, 4);
    EXPECT_EQ(e.find("color")->values[0].text, "blue");  // b overrides a
    EXPECT_EQ(e.find("color")->where.line, 3);
    ASSERT_EQ(e.find("size")->values.size(), 2u);         // the instance overrides both
    EXPECT_DOUBLE_EQ(e.find("size")->values[1].number, 5.0);
    ASSERT_EQ(e.children.size(), 1u);                      // a's child, inherited
    EXPECT_EQ(e.children[0].type, "inner");
    EXPECT_EQ(e.find("name")->where.line, 6);
}

// As Stage reads them: an include in an included file is relative to the world file's folder too.
TEST(StageWorld, AnIncludeIsReadRelativeToTheWorldFilesFolderAndIncludedOnce) {
    TempDir dir;
    dir.write("parts/box.inc", "define box model ( size [0.5 0.5 0.5] )\ninclude \"parts/more.inc\"\n");
    dir.write("parts/more.inc", "define tall box ( size [0.5 0.5 2] )\n");
    const std::string path = dir.write("w.world", kRoom + "include \"parts/box.inc\"\ninclude \"parts/box.inc\"\ntall ( pose [1 1 0 0] )\n");
    const StageConversion c = convert_stage_world_file(path);
    EXPECT_TRUE(has(c.warnings, "w.world:4: warning: 'parts/box.inc': already included"));
    const YAML::Node y = YAML::Load(c.yaml);
    ASSERT_EQ(y["obstacles"].size(), 1u);
    EXPECT_DOUBLE_EQ(y["obstacles"][0]["polygon"][0][0].as<double>(), 5.75);  // (1 - 0.25) + 5
}

TEST(StageWorld, IncludeCyclesMissingFilesAndDepthAreErrors) {
    TempDir dir;
    dir.write("a.inc", "include \"b.inc\"\n");
    dir.write("b.inc", "include \"a.inc\"\n");
    const std::string cyc = dir.write("cycle.world", kRoom + "include \"a.inc\"\n");
    try {
        convert_stage_world_file(cyc);
        ADD_FAILURE() << "an include cycle converted";
    } catch (const WorldFileError& e) {
        EXPECT_NE(std::string(e.what()).find("b.inc:1: 'a.inc': includes itself (an include cycle)"), std::string::npos) << e.what();
    }
    const std::string missing = dir.write("missing.world", kRoom + "\ninclude \"nowhere.inc\"\n");
    try {
        convert_stage_world_file(missing);
        ADD_FAILURE() << "a missing include converted";
    } catch (const WorldFileError& e) {
        EXPECT_NE(std::string(e.what()).find("missing.world:4: 'include': "), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("nowhere.inc"), std::string::npos) << e.what();
    }
    for (int i = 0; i < 20; ++i) dir.write("d" + std::to_string(i) + ".inc", "include \"d" + std::to_string(i + 1) + ".inc\"\n");
    dir.write("d20.inc", "");
    const std::string deep = dir.write("deep.world", kRoom + "include \"d0.inc\"\n");
    try {
        convert_stage_world_file(deep);
        ADD_FAILURE() << "21 nested includes converted";
    } catch (const WorldFileError& e) {
        EXPECT_NE(std::string(e.what()).find("includes nest deeper than 16 files"), std::string::npos) << e.what();
    }
    // A text read without a folder (a fuzzer's) may refuse includes.
    StageLimits no_includes;
    no_includes.allow_includes = false;
    EXPECT_THROW(parse_stage_text("include \"x.inc\"\n", "t.world", ".", no_includes), StageSyntaxError);
}

TEST(StageWorld, BadSyntaxIsAnErrorNamingFileLineAndWord) {
    expect_error("name \"unterminated\n", "t.world:1: '\"'", "unterminated string");
    expect_error(kRoom + "model\n(\n  pose [1 2 0 0]\n", "t.world:4: '('", "is never closed");
    expect_error(kRoom + "model ( pose [1 2 0 0 )\n", "t.world:3: '['", "a tuple holds only numbers and strings");
    expect_error(kRoom + "model ( pose [1 2 0 0 \n", "t.world:3: '['", "never closed");
    expect_error(kRoom + ")\n", "t.world:3: ')'", "closes nothing");
    expect_error(kRoom + "model ( pose 1.2.3 )\n", "t.world:3: '1.2.3'", "is not a number");
    expect_error(kRoom + "model ( pose )\n", "t.world:3: 'pose'", "needs a value");
    expect_error(kRoom + "model ( @ )\n", "t.world:3", "unexpected character '@'");
    expect_error("define a b ( )\ndefine b a ( )\na ( )\n", "'a': is defined in terms of itself (a define cycle)", "t.world:1");
    expect_error("define a model ( )\ndefine a model ( )\n", "t.world:2: 'a'", "is defined twice (first at t.world:1)");
    expect_error("define x\n", "t.world:1: 'define'", "define NAME PARENT ( ... )");
    expect_error("model ( define y model ( ) )\n", "t.world:1: 'define'", "top level");
}

TEST(StageWorld, EnormousInputsAreBoundedErrorsNotHangs) {
    // Each define holds ten of the one before: ten levels would be ten billion models.
    std::string text = "define l0 model ( )\n";
    for (int i = 1; i <= 10; ++i) {
        text += "define l" + std::to_string(i) + " model (";
        for (int k = 0; k < 10; ++k) text += " l" + std::to_string(i - 1) + "( )";
        text += " )\n";
    }
    text += "l10 ( )\n";
    const auto start = std::chrono::steady_clock::now();
    expect_error(text, "t.world", "more than 200000 entities");
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
    // A define of 400 properties used 6,000 times: 4.8 million tokens to read, past the bound
    // (which keeps what the expansion holds in memory to some hundred megabytes).
    std::string wide = "define a model ( ";
    for (int i = 0; i < 400; ++i) wide += "p" + std::to_string(i) + " 1 ";
    wide += ")\n";
    for (int i = 0; i < 6000; ++i) wide += "a ( )\n";
    expect_error(wide, "t.world", "the defines expand to too much (more than 2000000 tokens read)");
    // Plain models past the bound on models.
    std::string crowd;
    for (int i = 0; i < 200001; ++i) crowd += "model ( )\n";
    expect_error(crowd, "t.world:200001", "more than 200000 entities");
    StageLimits small;
    small.max_total_bytes = 1000;
    EXPECT_THROW(parse_stage_text(std::string(2000, ' '), "big.world", ".", small), StageSyntaxError);
    expect_error("name \"" + std::string(5000, 'x') + "\"\n", "t.world:1", "longer than 4096 characters");
    std::string nested;
    for (int i = 0; i < 100000; ++i) nested += "model ( ";
    expect_error(nested, "t.world:1: '('", "models nest deeper than 256 levels");
    // A chain of 70 defines, each the parent of the next.
    std::string chain = "define m0 model ( )\n";
    for (int i = 1; i <= 70; ++i) chain += "define m" + std::to_string(i) + " m" + std::to_string(i - 1) + " ( )\n";
    chain += "m70 ( )\n";
    expect_error(chain, "t.world", "defines nest deeper than 64 levels");
    // Each define uses the one before at the bottom of 200 plain levels: under the bound of
    // each kind, but 12,000 levels of recursion together; bounded together.
    std::string deep = "define d0 model ( )\n";
    for (int i = 1; i <= 60; ++i) {
        deep += "define d" + std::to_string(i) + " model ( ";
        for (int k = 0; k < 200; ++k) deep += "model ( ";
        deep += "d" + std::to_string(i - 1) + " ( ) ";
        for (int k = 0; k < 200; ++k) deep += ") ";
        deep += ")\n";
    }
    deep += "d60 ( )\n";
    expect_error(deep, "t.world", "models and defines nest deeper than 512 levels together");
    std::string many = "model ( ";
    for (int i = 0; i < 600; ++i) many += "p" + std::to_string(i) + " 1 ";
    expect_error(many + ")\n", "t.world:1: 'p512'", "a model has at most 512 different properties");
}

TEST(StageWorld, WhatTroupeCannotRepresentIsAnErrorNamingFileLineAndWord) {
    expect_error(kRoom + "model ( pose [1 1 0 0] laser_return 1 )\n", "t.world:3: 'laser_return'", "Stage 3's");
    expect_error(kRoom + "model ( pose [1 1 0 0] wobble 3 )\n", "t.world:3: 'wobble'", "is not a property troupe reads for a static obstacle");
    expect_error(kRoom + "position ( drive \"omni\" )\n", "t.world:3: 'omni'", "differential drive");
    expect_error(kRoom + "position ( drive \"car\" )\n", "t.world:3: 'car'", "differential drive");
    expect_error(kRoom + "position ( localization \"magic\" )\n", "t.world:3: 'magic'", "\"gps\" or \"odom\"");
    expect_error(kRoom + "position ( camera ( ) )\n", "t.world:3: 'camera'", "no camera image");
    expect_error(kRoom + "position ( laser ( ) )\n", "t.world:3: 'laser'", "Stage 3's");
    expect_error(kRoom + "position ( ranger ( scount 16 ) )\n", "t.world:3: 'scount'", "Stage 3's ranger syntax");
    expect_error(kRoom + "position ( ranger ( sensor ( fov 200 ) ) )\n", "t.world:3: 'fov'", "0 to 180 degrees");
    expect_error(kRoom + "position ( ranger ( sensor ( range [2 1] ) ) )\n", "t.world:3: 'range'", "0 <= min < max");
    expect_error(kRoom + "position ( blobfinder ( ) blobfinder ( ) )\n", "t.world:3: 'blobfinder'", "at most one blobfinder");
    expect_error(kRoom + "position ( name \"a.b\" )\n", "t.world:3: 'a.b'", "robot names");
    expect_error(kRoom + "position ( name \"r\" pose [1 0 0 0] )\nposition ( name \"r\" pose [2 0 0 0] )\n", "t.world:4: 'r'",
                 "is also the name of the robot at t.world:3");
    expect_error(kRoom + "ranger ( )\n", "t.world:3: 'ranger'", "belongs on a position model");
    expect_error(kRoom + "actuator ( )\n", "t.world:3: 'actuator'", "no actuator");
    expect_error(kRoom + "gizmo ( )\n", "t.world:3: 'gizmo'", "not a Stage model type troupe converts");
    expect_error(kRoom + "model ( pose [0 0 0 0] gripper_return 1 color \"yellow\" size [0.1 0.1 0.1] )\n", "t.world:3: 'gripper_return'",
                 "red, green or blue");
    expect_error(kRoom + "model ( pose [0 0 0 0] gripper_return 1 color \"red\" size [0.1 0.1 0.1] )\n"
                         "model ( pose [1 0 0 0] gripper_return 1 color \"red\" size [0.2 0.2 0.1] )\n",
                 "t.world:4", "troupe's pucks are all alike");
    expect_error(kRoom + "floorplan ( size [1 1 1] )\n", "t.world:3: 'floorplan'", "a second floor plan (the first is at t.world:1)");
    expect_error("floorplan ( size [10 8 1] pose [0 0 0 30] )\nmodel ( name \"home\" size [1 1 0] obstacle_return 0 )\n",
                 "t.world:1: 'floorplan'", "rotated floor plan");
    expect_error(kRoom + "model ( pose [6 0 0 0] size [1 1 1] )\n", "t.world:3: 'model'", "lies outside the floor plan");
    expect_error(kRoom + "model ( pose [0 0 0 0] size [0 1 1] )\n", "t.world:3: 'size'", "greater than 0");
    expect_error(kRoom + "model ( name \"home2\" pose [0 0 0 45] size [1 1 0] obstacle_return 0 )\n", "t.world:3: 'model'",
                 "multiple of 90 degrees");
    expect_error(kRoom + "model ( pose [0 0 0 0] block ( points 3 point[0] [0 0] point[1] [1 0] ) )\n", "t.world:3: 'point[2]'", "missing");
    expect_error(kRoom + "model ( pose [0 0 0 0] obstacle_return 0 fiducial_return 3 )\nmodel ( pose [1 0 0 0] obstacle_return 0 fiducial_return 3 )\n",
                 "t.world:4: 'fiducial_return'", "3 is also the beacon at t.world:3's");
    expect_error("model ( name \"home\" size [1 1 0] obstacle_return 0 )\n", "t.world", "no floor plan");
    expect_error("floorplan ( size [10 8 1] )\n", "t.world", "no home");
}

TEST(StageWorld, APoseOfThreeValuesIsReadAsStage4ReadsItWithAWarning) {
    const StageConversion c = convert_stage_world_text(kRoom + "model ( pose [1 1 45] size [0.5 0.5 0.5] )\n", "p.world", ".");
    EXPECT_TRUE(has(c.warnings, "p.world:3: warning: 'pose': Stage 4 reads [x y z a]"));
    const YAML::Node y = YAML::Load(c.yaml);
    EXPECT_DOUBLE_EQ(y["obstacles"][0]["polygon"][0][0].as<double>(), 5.75);  // not turned: 45 is a height
}

TEST(StageWorld, TroupesLoaderNamesTheConvertedYamlWhenItRefusesTheWorld) {
    TempDir dir;
    const std::string path = dir.write("overlap.world", kRoom + "position ( name \"a\" pose [1 1 0 0] )\nposition ( name \"b\" pose [1.1 1 0 0] )\n");
    try {
        load_world_file(path);
        ADD_FAILURE() << "two overlapping robots loaded";
    } catch (const WorldFileError& e) {
        EXPECT_NE(std::string(e.what()).find("overlap.world (as converted to YAML; troupe-import-stage shows it)"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("overlaps robots[0] (a)"), std::string::npos) << e.what();
    }
}

TEST(StageWorld, OriginsNestedModelsAndRgbaColoursArePlacedAsStagePlacesThem) {
    const std::string text = kRoom +
                             "model ( name \"shelf\" pose [1 1 0 90] origin [0.5 0 0 0] size [1 0.2 1]\n"
                             "        model ( name \"box\" pose [1 0 0 0] size [0.2 0.2 0.2] ) )\n"
                             "define crate model ( size [0.4 0.4 0.4] mass 3 color_rgba [0 0.5 1 1] )\n"
                             "crate ( pose [-1 -1 0 0] )\n";
    const YAML::Node y = YAML::Load(convert_stage_world_text(text, "o.world", ".").yaml);
    ASSERT_EQ(y["obstacles"].size(), 2u);
    // The shelf's body: its pose (1, 1) turned 90 degrees, moved by origin 0.5 along its own x: (1, 1.5), then + (5, 4).
    double cx = 0, cy = 0;
    for (const auto& v : y["obstacles"][0]["polygon"]) cx += v[0].as<double>() / 4, cy += v[1].as<double>() / 4;
    EXPECT_NEAR(cx, 6.0, 1e-9);
    EXPECT_NEAR(cy, 5.5, 1e-9);
    // The box inside it, at [1 0] in the shelf's frame: (1, 2), then + (5, 4).
    cx = cy = 0;
    for (const auto& v : y["obstacles"][1]["polygon"]) cx += v[0].as<double>() / 4, cy += v[1].as<double>() / 4;
    EXPECT_NEAR(cx, 6.0, 1e-9);
    EXPECT_NEAR(cy, 6.0, 1e-9);
    EXPECT_EQ(y["object_kinds"][0]["colour"].as<unsigned>(), 0x0080FFu);
}

TEST(StageWorld, OdometryErrorsAndSidewaysBoundsAreWarnedOfNotDropped) {
    const StageConversion c = convert_stage_world_text(
        kRoom + "position ( name \"r\" localization \"odom\" odom_error [0.05 0.05 0 0.1]\n"
                "           velocity_bounds [-0.4 0.6 -0.2 0.2 0 0 -45 30] acceleration_bounds [-1 1 0 0 0 0 -90 90] )\n",
        "v.world", ".");
    EXPECT_TRUE(has(c.warnings, "v.world:3: warning: 'odom_error': troupe's odometry is exact"));
    EXPECT_TRUE(has(c.warnings, "v.world:4: warning: 'velocity_bounds': a differential drive does not move sideways"));
    EXPECT_TRUE(has(c.warnings, "v.world:4: warning: 'acceleration_bounds'"));
    const YAML::Node m = YAML::Load(c.yaml)["robot_models"][0];
    EXPECT_DOUBLE_EQ(m["max_speed_mps"].as<double>(), 0.6);
    EXPECT_DOUBLE_EQ(m["max_turn_rate_dps"].as<double>(), 45.0);
    EXPECT_EQ(m["name"].as<std::string>(), "position");  // no define: named after its type
}
