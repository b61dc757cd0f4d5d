// The bumper against hand-computed contacts: the arena's walls and interior
// walls, another robot and a puck at known bearings, the contact tolerance,
// arcs across the heading's seam, its world-file entry and the wire.
#include "world_errors.hpp"
#include "device_proxies.hpp"
#include "devices/bumper.hpp"
#include "devices/sense_devices.hpp"
#include "lcm_codec.hpp"
#include "simulation.hpp"
#include "world_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

using namespace troupe;

namespace {

struct Scene {
    SensorScene scene{4.0, 4.0, 1.0, 0.5};
    Scene& robot(double x, double y, double radius) {
        scene.robot_positions.push_back({x, y});
        scene.robot_radii_m.push_back(radius);
        scene.robot_present.push_back(1);
        scene.max_robot_radius_m = std::max(scene.max_robot_radius_m, radius);
        return *this;
    }
    Scene& puck(double x, double y, bool visible = true) {
        scene.puck_positions.push_back({x, y});
        scene.puck_colours.push_back(Colour::Red);
        scene.puck_visible.push_back(visible ? 1 : 0);
        return *this;
    }
    const SensorScene& built() {
        scene.puck_radius_m = 0.05;
        scene.robot_grid.rebuild(scene.robot_positions, scene.robot_present);
        scene.puck_grid.rebuild(scene.puck_positions, scene.puck_visible);
        return scene;
    }
};

// Four arcs: front (-45, 45), left, rear, right; robot 0 of radius 0.1 senses.
std::vector<std::uint8_t> pressed(const SensorScene& scene, Pose2 body, double tolerance_m = 0.005) {
    BumperDef d;
    d.segments = even_segments(4);
    d.contact_tolerance_m = tolerance_m;
    BumperData out;
    sense(d, {scene, 0, body, 0.1, nullptr}, out);
    EXPECT_EQ(out.segments.size(), 4u);
    return out.pressed;
}

using Flags = std::vector<std::uint8_t>;

}  // namespace

TEST(Bumper, EvenSegmentsAreCentredOnTheHeadingAndArcsAcrossTheSeamHoldTheirBearings) {
    const auto s = even_segments(4);
    EXPECT_DOUBLE_EQ(s[0].start_deg, -45.0);
    EXPECT_DOUBLE_EQ(s[0].end_deg, 45.0);
    EXPECT_DOUBLE_EQ(s[2].start_deg, 135.0);
    EXPECT_TRUE(segment_holds(s[0], deg_to_rad(-30)));
    EXPECT_FALSE(segment_holds(s[0], deg_to_rad(50)));
    EXPECT_TRUE(segment_holds(s[2], deg_to_rad(-170)));  // the rear arc spans the +-180 seam
    EXPECT_TRUE(segment_holds(s[2], deg_to_rad(170)));
    EXPECT_TRUE(segment_holds({300, 420}, deg_to_rad(30)));
    EXPECT_TRUE(segment_holds({0, 360}, deg_to_rad(-123)));
}

TEST(Bumper, AWallTouchingTheBodyPressesTheArcFacingItOnlyWithinTheTolerance) {
    Scene s;
    s.robot(0.103, 2.0, 0.1);  // 3 mm from the left wall x = 0
    const SensorScene& scene = s.built();
    EXPECT_EQ(pressed(scene, {0.103, 2.0, 0}), (Flags{0, 0, 1, 0}));          // facing +x: the wall is behind
    EXPECT_EQ(pressed(scene, {0.103, 2.0, kPi / 2}), (Flags{0, 1, 0, 0}));    // facing +y: on the left
    EXPECT_EQ(pressed(scene, {0.103, 2.0, 0}, 0.002), (Flags{0, 0, 0, 0}));  // 3 mm is not within 2 mm
}

TEST(Bumper, InACornerTwoArcsArePressed) {
    Scene s;
    s.robot(3.9, 3.9, 0.1);
    EXPECT_EQ(pressed(s.built(), {3.9, 3.9, 0}), (Flags{1, 1, 0, 0}));  // ahead (+x wall) and left (+y wall)
}

TEST(Bumper, AnInteriorWallPressesAtTheBearingOfItsNearestPoint) {
    Scene s;
    s.robot(2.0, 2.0, 0.1);
    s.scene.interior_walls.push_back({{1.0, 1.898}, {3.0, 1.898}});  // 2 mm below the body
    EXPECT_EQ(pressed(s.built(), {2.0, 2.0, 0}), (Flags{0, 0, 0, 1}));  // on the right
}

TEST(Bumper, AnotherRobotAndAPuckOnTheFloorPressButAHeldPuckDoesNot) {
    Scene s;
    s.robot(2.0, 2.0, 0.1).robot(2.0, 2.252, 0.15);  // 2 mm gap, on the left
    s.puck(2.153, 2.0);                               // 3 mm gap, ahead
    s.puck(2.0, 1.85, false);                          // touching on the right, but held by a gripper
    EXPECT_EQ(pressed(s.built(), {2.0, 2.0, 0}), (Flags{1, 1, 0, 0}));
    Scene far;
    far.robot(2.0, 2.0, 0.1).robot(2.0, 2.26, 0.15);  // 10 mm
    EXPECT_EQ(pressed(far.built(), {2.0, 2.0, 0}), (Flags{0, 0, 0, 0}));
}

namespace {
const std::string kWorld = R"(name: t
arena: {width_m: 4, height_m: 4}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 4}
robot_models:
  - name: small
    radius_m: 0.05
    devices:
)";
const std::string kRobots = R"(robots:
  - {name: r0, x_m: 0.053, y_m: 2, heading_deg: 0, model: small}
  - {name: r1, x_m: 3, y_m: 2, heading_deg: 0}
)";

void expect_error(const std::string& devices, const std::string& where, const std::string& what) {
    test::expect_world_error(kWorld + devices + kRobots, where, what);
}
}  // namespace

TEST(BumperLoader, SegmentsAndCountLoadAndTheRobotAgainstTheWallReadsItsRearPressed) {
    const WorldDef w = load_world_text(kWorld + R"(      - {type: bumper, segments: [[-60, 60], [120, 240]], contact_tolerance_m: 0.004}
      - {type: bumper, count: 8}
)" + kRobots, "ok.yaml");
    const std::vector<RobotModel> models = w.models();
    const auto& bumpers = models[1].devices.bumpers;
    ASSERT_EQ(bumpers.size(), 2u);
    ASSERT_EQ(bumpers[0].segments.size(), 2u);
    EXPECT_DOUBLE_EQ(bumpers[0].segments[1].end_deg, 240.0);
    EXPECT_DOUBLE_EQ(bumpers[0].contact_tolerance_m, 0.004);
    EXPECT_EQ(bumpers[1].segments.size(), 8u);
    EXPECT_DOUBLE_EQ(bumpers[1].contact_tolerance_m, 0.005);

    Simulation sim(w, 1);
    const auto& read = sim.readings(0).devices.bumpers;
    ASSERT_EQ(read.size(), 2u);
    EXPECT_EQ(read[0].pressed, (Flags{0, 1}));
    EXPECT_EQ(read[1].pressed, (Flags{0, 0, 0, 0, 1, 0, 0, 0}));  // the arc centred on 180 deg
    EXPECT_TRUE(sim.readings(1).devices.bumpers.empty());
    const auto geometry = device_geometry(models[1]);
    ASSERT_EQ(geometry.size(), 2u);
    EXPECT_EQ(geometry[1].type, "bumper");
    ASSERT_EQ(geometry[0].cones.size(), 2u);
    EXPECT_NEAR(geometry[0].cones[1].yaw_rad, kPi, 1e-12);
    EXPECT_NEAR(geometry[0].cones[1].fov_rad, deg_to_rad(120), 1e-12);
    EXPECT_DOUBLE_EQ(geometry[0].cones[1].min_range_m, 0.05);
}

TEST(BumperLoader, EachBadEntryIsRefusedNamingWhatIsWrong) {
    expect_error("      - {type: bumper, count: 4, pose: [0, 0, 0]}\n", "devices[0].pose", "takes no pose");
    expect_error("      - {type: bumper}\n", "devices[0]", "either segments");
    expect_error("      - {type: bumper, count: 4, segments: [[0, 90]]}\n", "devices[0]", "either segments");
    expect_error("      - {type: bumper, count: 0}\n", "devices[0].count", "1 to 360");
    expect_error("      - {type: bumper, segments: [[90, 10]]}\n", "devices[0].segments[0]", "greater than start_deg");
    expect_error("      - {type: bumper, segments: [[0, 400]]}\n", "devices[0].segments[0]", "by at most 360");
    expect_error("      - {type: bumper, segments: [[0]]}\n", "devices[0].segments[0]", "[start_deg, end_deg]");
    expect_error("      - {type: bumper, count: 4, contact_tolerance_m: 0.5}\n", "devices[0].contact_tolerance_m", "0 to 0.1");
    expect_error("      - {type: bumper, count: 4, radius_m: 0.1}\n", "devices[0].radius_m", "unknown key");
}

TEST(BumperWire, PressedFlagsAndArcsReachTheClientsProxy) {
    RobotReadings in;
    BumperData b;
    b.segments = {{-45, 45}, {135, 225}};
    b.pressed = {0, 1};
    in.devices.bumpers = {b};
    troupe_lcm::robot_data_t msg{};
    encode_readings(in, msg);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
    ASSERT_EQ(msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
    troupe_lcm::robot_data_t back{};
    ASSERT_EQ(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
    const client::Readings r = client::readings_from(back);
    ASSERT_EQ(r.bumpers.size(), 1u);
    ASSERT_EQ(r.bumpers[0].segments.size(), 2u);
    EXPECT_FALSE(r.bumpers[0].segments[0].pressed);
    EXPECT_TRUE(r.bumpers[0].segments[1].pressed);
    EXPECT_NEAR(r.bumpers[0].segments[0].start_rad, -kPi / 4, 1e-6);
    EXPECT_NEAR(r.bumpers[0].segments[1].bearing_rad(), kPi, 1e-6);
}

TEST(BumperDocs, TheKeysTableOfDevicesMdIsTheKeyRows) {
    std::ifstream in(std::string(TROUPE_SOURCE_DIR) + "/docs/DEVICES.md");
    std::stringstream docs;
    docs << in.rdbuf();
    const std::string rows = markdown_rows(bumper_keys(), BumperDef{});
    EXPECT_NE(docs.str().find(rows), std::string::npos) << "docs/DEVICES.md should hold, as printed from the table:\n" << rows;
}
