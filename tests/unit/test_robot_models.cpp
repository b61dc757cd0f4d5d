// Robot models: a world may declare kinds of robot (body and devices, each
// with its pose on the body) and each robot names one. The loader refuses a
// bad model naming the key; the simulation gives each robot its own body,
// limits and devices; a world without models is the study's robot.
#include "world_errors.hpp"
#include "device_sections.hpp"
#include "devices/sense_devices.hpp"
#include "lcm_codec.hpp"
#include "simulation.hpp"
#include "test_worlds.hpp"
#include "world_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

using namespace troupe;

namespace {

const std::string kTwoKinds = R"(name: kinds
arena: {width_m: 6, height_m: 6}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}
robot_models:
  - name: small
    radius_m: 0.05
    max_speed_mps: 0.2
    devices:
      - {type: blobfinder, fov_deg: 60, max_range_m: 0.5}
  - name: rear_laser
    devices:
      - {type: laser, pose: [-0.1, 0.0, 180], samples: 3, fov_deg: 20, max_range_m: 5}
      - {type: gripper, reach_m: 0.1}
robots:
  - {name: big, x_m: 3, y_m: 3}
  - {name: tiny, model: small, x_m: 3, y_m: 1}
  - {name: back, model: rear_laser, x_m: 5, y_m: 5}
)";

std::string error_of(const std::string& text) { return test::world_error_of(text, "models.yaml"); }

std::string with_models(const std::string& models, const std::string& robots = "robots: [{name: a, x_m: 3, y_m: 3}]\n") {
    return "arena: {width_m: 6, height_m: 6}\nhome: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}\nrobot_models:\n" + models + robots;
}

}  // namespace

TEST(RobotModels, AWorldWithoutModelsHasOnlyTheStudysRobot) {
    const WorldDef w = load_world_file(std::string(TROUPE_SOURCE_DIR) + "/worlds/env1.yaml");
    const auto models = w.models();
    ASSERT_EQ(models.size(), 1u);
    EXPECT_EQ(models[0].name, "default");
    ASSERT_TRUE(models[0].devices.laser && models[0].devices.blobfinder && models[0].devices.gripper);
    EXPECT_EQ(models[0].devices.laser->samples, w.laser.samples);
    EXPECT_TRUE(models[0].devices.laser->mount.is_body_centre());
    for (const RobotDef& r : w.robots) EXPECT_EQ(r.model, 0);
}

TEST(RobotModels, EachRobotGetsItsModelsBodyLimitsAndDevices) {
    const WorldDef w = load_world_text(kTwoKinds, "kinds.yaml");
    ASSERT_EQ(w.models().size(), 3u);
    Simulation sim(w, 1);
    EXPECT_DOUBLE_EQ(sim.robot_model(0).body.radius_m, 0.15);
    EXPECT_EQ(sim.robot_model(1).name, "small");
    EXPECT_DOUBLE_EQ(sim.robot_model(1).body.radius_m, 0.05);

    // The small robot's speed limit is its model's, not the study's 0.5 m/s.
    EXPECT_TRUE(sim.set_command(1, {1.0, 0.0, GripperAction::None}));
    EXPECT_FALSE(sim.set_command(0, {0.5, 0.0, GripperAction::None}));
    sim.step();
    EXPECT_NEAR(sim.readings(1).position2d.vx_mps, 0.2, 1e-4);

    // No laser, no gripper: they read empty, and a gripper command does nothing.
    EXPECT_TRUE(sim.readings(1).laser.ranges_m.empty());
    EXPECT_EQ(sim.readings(1).gripper.paddles, PaddleState::None);
    sim.set_command(1, {0.0, 0.0, GripperAction::Close});
    sim.step();
    EXPECT_EQ(sim.readings(1).gripper.paddles, PaddleState::None);
    EXPECT_EQ(sim.readings(1).blobfinder.width_px, 320);

    // The third robot has no camera: a 0 x 0 blobfinder.
    EXPECT_EQ(sim.readings(2).blobfinder.width_px, 0);
    EXPECT_TRUE(sim.readings(2).blobfinder.blobs.empty());
    EXPECT_EQ(sim.readings(2).gripper.paddles, PaddleState::Open);
}

TEST(RobotModels, ALaserMountedBackwardsSeesTheWallBehindAtItsOffset) {
    // The rear laser sits 0.1 m behind the centre, facing back: the wall at x = 6
    // is behind a robot at x = 5 heading -x... here the robot heads +x (yaw 0),
    // so the laser looks toward x = 0 from x = 4.9: 4.9 m to the wall.
    const WorldDef w = load_world_text(kTwoKinds, "kinds.yaml");
    Simulation sim(w, 1);
    const LaserScan& scan = sim.readings(2).laser;
    ASSERT_EQ(scan.ranges_m.size(), 3u);
    EXPECT_NEAR(scan.ranges_m[1], 4.9, 1e-5);
}

TEST(RobotModels, OtherRobotsAreSeenWithTheirOwnRadius) {
    WorldDef w = test::bare_world(10.0);
    RobotModel small{"small", {}, {}};
    small.body.radius_m = 0.05;
    w.robot_models.push_back(small);
    test::add_robot(w, "eye", 2.0, 5.0, 0.0);
    w.robots.push_back({"target", {5.0, 5.0, 0.0}, 1});
    Simulation sim(w, 1);
    const LaserScan& scan = sim.readings(0).laser;
    EXPECT_NEAR(scan.ranges_m[90], 3.0 - 0.05, 1e-5);  // the beam straight ahead meets the small disc
}

TEST(RobotModels, TheGeometryCarriesEveryModelAndEachRobotsIndex) {
    const WorldDef w = load_world_text(kTwoKinds, "kinds.yaml");
    troupe_lcm::world_geometry_t g{};
    encode_geometry(w, g);
    ASSERT_EQ(g.models_count, 3);
    EXPECT_EQ(g.models[1].name, "small");
    EXPECT_DOUBLE_EQ(g.models[1].radius_m, 0.05);
    ASSERT_EQ(g.models[1].devices_count, 1);
    EXPECT_EQ(g.models[1].devices[0].type, "blobfinder");
    ASSERT_EQ(g.models[2].devices_count, 2);
    EXPECT_EQ(g.models[2].devices[0].type, "laser");
    EXPECT_NEAR(g.models[2].devices[0].cone_x_m[0], -0.1, 1e-6);
    EXPECT_NEAR(std::abs(g.models[2].devices[0].cone_yaw_rad[0]), kPi, 1e-6);
    EXPECT_EQ(g.robot_models, (std::vector<std::int32_t>{0, 1, 2}));
    // The default model's devices: laser, blobfinder, gripper.
    ASSERT_EQ(g.models[0].devices_count, 3);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(g.getEncodedSize()));
    EXPECT_GT(g.encode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
}

TEST(RobotModels, BadModelsAreRefusedNamingTheKey) {
    struct Case { std::string text, where, what; };
    const Case cases[] = {
        {with_models("  - {name: k, devices: [{type: sonar}]}\n"), "robot_models[0].devices[0].type", "unknown device 'sonar'"},
        {with_models("  - {name: k, devices: [{type: laser}, {type: laser}]}\n"), "robot_models[0].devices[1]", "at most one laser"},
        {with_models("  - {name: k, devices: [{type: laser, samples: 0}]}\n"), "robot_models[0].devices[0].samples", "must be from 1 to 4096"},
        {with_models("  - {name: k, devices: [{type: laser, range_m: 3}]}\n"), "robot_models[0].devices[0].range_m", "unknown key"},
        {with_models("  - {name: k, devices: [{type: laser, pose: [1, 2]}]}\n"), "robot_models[0].devices[0].pose", "[x_m, y_m, yaw_deg]"},
        {with_models("  - {name: k, devices: [{type: gripper, pose: [0, 0, 0]}]}\n"), "robot_models[0].devices[0].pose", "takes no pose"},
        {with_models("  - {name: k, radius_m: 0}\n"), "robot_models[0].radius_m", "must be from 0.02"},
        {with_models("  - {name: default}\n"), "robot_models[0].name", "used twice"},
        {with_models("  - {name: k}\n  - {name: k}\n"), "robot_models[1].name", "used twice"},
        {with_models("  - {name: 'a b'}\n"), "robot_models[0].name", "letters, digits"},
        {with_models("  - {name: k}\n", "robots: [{name: a, model: q, x_m: 3, y_m: 3}]\n"), "robots[0].model", "no robot model named 'q'"},
        {with_models("  - {name: k, radius_m: 2}\n", "robots: [{name: a, model: k, x_m: 1, y_m: 3}]\n"), "robots[0]", "outside"},
        {with_models("  - {name: k, devices: [{type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: bumper, count: 8}]}\n"), "robot_models[0].devices[4]", "at most 4096 beams, segments and devices"},
        {with_models("  - {name: m0, devices: [{type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1000}}]}\n  - {name: m1, devices: [{type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1000}}]}\n  - {name: m2, devices: [{type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1000}}]}\n  - {name: m3, devices: [{type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1000}}]}\n  - {name: m4, devices: [{type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1024}}, {type: ranger, ring: {count: 1000}}]}\n"), "robot_models[4]", "at most 16384 beams, segments and devices"},
    };
    for (const Case& c : cases) {
        const std::string msg = error_of(c.text);
        EXPECT_NE(msg.find(c.where), std::string::npos) << c.text << "\nmessage: " << msg;
        EXPECT_NE(msg.find(c.what), std::string::npos) << c.text << "\nmessage: " << msg;
    }
}

TEST(RobotModels, AJoiningRobotMayNameItsModel) {
    const std::string text = with_models("  - {name: small, radius_m: 0.05}\n",
                                         "robots: [{name: a, x_m: 3, y_m: 3}]\n"
                                         "events:\n  - {at_step: 2, event: robot_join, robot: b, model: small, to: {x_m: 5, y_m: 5}}\n");
    const WorldDef w = load_world_text(text, "join.yaml");
    ASSERT_EQ(w.events.size(), 1u);
    EXPECT_EQ(w.events[0].model, "small");
    EXPECT_NE(error_of(with_models("  - {name: small}\n", "robots: [{name: a, x_m: 3, y_m: 3}]\n"
                                   "events:\n  - {at_step: 2, event: robot_join, robot: b, model: big, to: random}\n"))
                  .find("no robot model named 'big'"),
              std::string::npos);
}

namespace {
std::string source_text(const std::string& relative) {
    std::ifstream in(std::string(TROUPE_SOURCE_DIR) + "/" + relative);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}
}  // namespace

// The device table has a row in every layer: the core's kinds, the world file's
// sections, the viewer's drawing styles and the docs. A kind added to one and not
// to another fails here, naming it.
TEST(DeviceTable, EveryLayerHasARowForEveryType) {
    const std::string viewer = source_text("tools/viewer/web/viewer.js");
    const std::string styles = viewer.substr(viewer.find("const DEVICE_STYLES"), 2000);
    const std::string docs = source_text("docs/DEVICES.md");
    for (const std::string_view type : kDeviceTypes) {
        const std::string t(type);
        EXPECT_NE(find_device_section(type), nullptr) << t << ": no row in server/io/device_sections.cpp";
        EXPECT_NE(styles.find("  " + t + ": {"), std::string::npos) << t << ": no row in viewer.js DEVICE_STYLES";
        EXPECT_NE(docs.find("`" + t + "`"), std::string::npos) << t << ": not in docs/DEVICES.md";
    }
    for (const DeviceSection& s : device_sections()) {
        bool known = false;
        for (const std::string_view type : kDeviceTypes) known = known || type == s.type;
        EXPECT_TRUE(known) << s.type << ": a world-file row without a kind in devices/device_set.hpp";
    }
}
