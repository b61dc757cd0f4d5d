// The ranger against hand-computed geometry (walls, robots, pucks, occlusion,
// cone width, range limits, the device's pose), its noise, its world-file
// entry and its trip through the wire to the client's proxy.
#include "world_errors.hpp"
#include "device_proxies.hpp"
#include "devices/ranger.hpp"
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

// A 10 x 10 m arena with robots (x, y, radius) and pucks of radius 0.05 m; robot 0 senses.
struct Scene {
    SensorScene scene{10.0, 10.0, 1.0, 0.5};
    Scene& robot(double x, double y, double radius = 0.15) {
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
    Scene& wall(Vec2 a, Vec2 b) { scene.interior_walls.push_back({a, b}); return *this; }
    const SensorScene& built() {
        scene.puck_radius_m = 0.05;
        scene.robot_grid.rebuild(scene.robot_positions, scene.robot_present);
        scene.puck_grid.rebuild(scene.puck_positions, scene.puck_visible);
        return scene;
    }
};

RangerDef one_beam(double fov_deg = 0.0, int rays = 1, double max_m = 9.0) {
    RangerDef d;
    d.beams = {{0.0, 0.0, 0.0}};
    d.fov_deg = fov_deg;
    d.rays_per_beam = rays;
    d.max_range_m = max_m;
    return d;
}

RangerData sensed(const RangerDef& d, const SensorScene& scene, Pose2 body, Stream* noise = nullptr) {
    RangerData out;
    sense(d, {scene, 0, body, 0.15, noise}, out);
    return out;
}

Vec2 dir_deg(double deg) { return {std::cos(deg_to_rad(deg)), std::sin(deg_to_rad(deg))}; }

}  // namespace

TEST(Ranger, AFourBeamRingReadsTheWallsAroundItFromEachBeamsOrigin) {
    Scene s;
    s.robot(3, 5);
    RangerDef d = one_beam(0.0, 1, 8.0);
    d.beams = ring_beams(4, 0.1, 0.0);  // ahead, left, behind, right
    const RangerData r = sensed(d, s.built(), {3, 5, 0});
    ASSERT_EQ(r.ranges_m.size(), 4u);
    EXPECT_NEAR(r.ranges_m[0], 10 - 3 - 0.1, 1e-5);
    EXPECT_NEAR(r.ranges_m[1], 5 - 0.1, 1e-5);
    EXPECT_NEAR(r.ranges_m[2], 3 - 0.1, 1e-5);
    EXPECT_NEAR(r.ranges_m[3], 5 - 0.1, 1e-5);
    // Each beam's pose on the body goes with the reading.
    EXPECT_NEAR(r.beams[1].x_m, 0.0, 1e-12);
    EXPECT_NEAR(r.beams[1].y_m, 0.1, 1e-12);
    EXPECT_DOUBLE_EQ(r.beams[1].yaw_deg, 90.0);
    EXPECT_DOUBLE_EQ(r.max_range_m, 8.0);
}

TEST(Ranger, TheDevicesPoseMovesTheWholeSetAndTheBodysHeadingTurnsIt) {
    Scene s;
    s.robot(3, 5);
    RangerDef d = one_beam(0.0, 1, 8.0);
    d.beams = {{0.1, 0.0, 0.0}};
    d.mount = {0.0, 0.2, 90.0};  // on the left of the body, facing left: the beam is at (0, 0.3) facing +y
    const RangerData r = sensed(d, s.built(), {3, 5, 0});
    EXPECT_NEAR(r.beams[0].x_m, 0.0, 1e-12);
    EXPECT_NEAR(r.beams[0].y_m, 0.3, 1e-12);
    EXPECT_NEAR(r.ranges_m[0], 5 - 0.3, 1e-5);
    // The body turned to face -x: the beam sits 0.3 m to its left, at y = 4.7, and looks along -y.
    const RangerData turned = sensed(d, s.built(), {3, 5, kPi});
    EXPECT_NEAR(turned.ranges_m[0], 5 - 0.3, 1e-5);
    const RangerData up = sensed(d, s.built(), {3, 5, kPi / 2});  // facing +y: the beam looks along -x
    EXPECT_NEAR(up.ranges_m[0], 3 - 0.3, 1e-5);
}

TEST(Ranger, ARobotReadsToItsNearSurfaceAndHidesWhatIsBehindIt) {
    Scene s;
    s.robot(2, 5).robot(4, 5, 0.1).robot(6, 5);
    const RangerData r = sensed(one_beam(), s.built(), {2, 5, 0});
    EXPECT_NEAR(r.ranges_m[0], 2 - 0.1, 1e-5);  // the small robot, not the one behind it
}

TEST(Ranger, AnInteriorWallReadsAndHidesARobotBehindIt) {
    Scene s;
    s.robot(2, 5).robot(6, 5).wall({4, 3}, {4, 7});
    EXPECT_NEAR(sensed(one_beam(), s.built(), {2, 5, 0}).ranges_m[0], 2.0, 1e-5);
}

TEST(Ranger, TheConeSeesARobotBesideItsCentreLineThatASingleRayMisses) {
    Scene s;
    s.robot(2, 5);
    const Vec2 other = Vec2{2, 5} + 2.0 * dir_deg(6.0);  // 6 deg left, 2 m away: the disc spans 1.7 to 10.3 deg
    s.robot(other.x(), other.y());
    const SensorScene& scene = s.built();
    EXPECT_NEAR(sensed(one_beam(0.0, 1), scene, {2, 5, 0}).ranges_m[0], 8.0, 1e-5);  // the wall ahead
    // Five rays over 15 deg: -7.5, -3.75, 0, 3.75, 7.5 deg; the nearest hit is on the ray at 7.5 deg.
    const double at_7_5 = ray_disc({2, 5}, dir_deg(7.5), other, 0.15);
    const double at_3_75 = ray_disc({2, 5}, dir_deg(3.75), other, 0.15);
    EXPECT_NEAR(sensed(one_beam(15.0, 5), scene, {2, 5, 0}).ranges_m[0], std::min(at_7_5, at_3_75), 1e-5);
    EXPECT_LT(std::min(at_7_5, at_3_75), 2.0);
    // A 2 deg cone (rays at -1, -0.5, 0, 0.5, 1 deg) still misses it.
    EXPECT_NEAR(sensed(one_beam(2.0, 5), scene, {2, 5, 0}).ranges_m[0], 8.0, 1e-5);
}

TEST(Ranger, ReadingsAreClampedToTheRangeAndNothingWithinMaxReadsMax) {
    Scene s;
    s.robot(2, 5).robot(2.25, 5, 0.05);  // its surface 0.2 m ahead
    RangerDef d = one_beam(0.0, 1, 3.0);
    d.min_range_m = 0.3;
    const SensorScene& scene = s.built();
    EXPECT_FLOAT_EQ(sensed(d, scene, {2, 5, 0}).ranges_m[0], 0.3f);        // too near: min
    EXPECT_FLOAT_EQ(sensed(d, scene, {2, 5, kPi}).ranges_m[0], 2.0f);      // the wall behind, 2 m
    EXPECT_FLOAT_EQ(sensed(d, scene, {2, 5, kPi / 2}).ranges_m[0], 3.0f);  // 5 m to the wall: nothing within 3
}

TEST(Ranger, PucksReflectOnlyForARangerThatSeesThemAndNotWhenHeld) {
    Scene s;
    s.robot(2, 5).puck(3, 5).puck(2, 6, false);  // one ahead on the floor, one held, to the left
    const SensorScene& scene = s.built();
    RangerDef d = one_beam();
    EXPECT_NEAR(sensed(d, scene, {2, 5, 0}).ranges_m[0], 8.0, 1e-5);  // a sonar looks over it
    d.sees_pucks = true;
    EXPECT_NEAR(sensed(d, scene, {2, 5, 0}).ranges_m[0], 1.0 - 0.05, 1e-5);
    EXPECT_NEAR(sensed(d, scene, {2, 5, kPi / 2}).ranges_m[0], 5.0, 1e-5);  // the held one is not there
}

TEST(Ranger, ZeroNoiseIsExactAndASeededStreamRepeatsAndLeavesMaxReadingsAlone) {
    Scene s;
    s.robot(5, 5);
    RangerDef d = one_beam(0.0, 1, 4.9);
    d.beams = ring_beams(8, 0.0, 0.0);  // ahead, diagonals, sides, behind: 5 m on the axes, 7.07 on the diagonals
    const SensorScene& scene = s.built();
    const RangerData exact = sensed(d, scene, {5, 5, 0});
    d.max_range_m = 9.0;
    const RangerData clean = sensed(d, scene, {5, 5, 0});
    EXPECT_FLOAT_EQ(clean.ranges_m[0], 5.0f);
    EXPECT_NEAR(clean.ranges_m[1], 5.0 * std::sqrt(2.0), 1e-5);
    Stream quiet(7, "ranger0/r0");
    EXPECT_EQ(sensed(d, scene, {5, 5, 0}, &quiet).ranges_m, clean.ranges_m);  // noise_sd_m 0: the stream is not used
    d.noise_sd_m = 0.05;
    Stream a(7, "ranger0/r0"), b(7, "ranger0/r0"), c(8, "ranger0/r0");
    const RangerData na = sensed(d, scene, {5, 5, 0}, &a), nb = sensed(d, scene, {5, 5, 0}, &b), nc = sensed(d, scene, {5, 5, 0}, &c);
    EXPECT_EQ(na.ranges_m, nb.ranges_m);
    EXPECT_NE(na.ranges_m, nc.ranges_m);
    EXPECT_NE(na.ranges_m, clean.ranges_m);
    for (std::size_t i = 0; i < 8; ++i) EXPECT_NEAR(na.ranges_m[i], clean.ranges_m[i], 0.3);
    // Beyond max: exactly max, noise or not.
    d.max_range_m = 4.9;
    Stream e(7, "ranger0/r0");
    EXPECT_EQ(sensed(d, scene, {5, 5, 0}, &e).ranges_m, exact.ranges_m);
    for (float v : exact.ranges_m) EXPECT_FLOAT_EQ(v, 4.9f);
}

namespace {
const std::string kWorld = R"(name: t
arena: {width_m: 4, height_m: 4}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 4}
robot_models:
  - name: pioneer
    devices:
)";
const std::string kRobots = R"(robots:
  - {name: r0, x_m: 2, y_m: 2, heading_deg: 0, model: pioneer}
  - {name: r1, x_m: 3, y_m: 2, heading_deg: 0}
)";

void expect_error(const std::string& devices, const std::string& where, const std::string& what) {
    test::expect_world_error(kWorld + devices + kRobots, where, what);
}
}  // namespace

TEST(RangerLoader, ARingAnUnevenRingAndAnExplicitListLoadWithTheirKeys) {
    const WorldDef w = load_world_text(kWorld + R"(      - {type: ranger, ring: {count: 16, radius_m: 0.2}, fov_deg: 15, max_range_m: 5, noise_sd_m: 0.01}
      - {type: ranger, pose: [0.1, 0, 0], ring: {bearings_deg: [-90, -50, 50, 90], radius_m: 0.05}, rays_per_beam: 3, sees_pucks: true}
      - {type: ranger, beams: [[0.1, 0.05, 10], [0.1, -0.05, -10]], min_range_m: 0.02, max_range_m: 0.1}
)" + kRobots, "ok.yaml");
    const std::vector<RobotModel> models = w.models();
    ASSERT_EQ(models.size(), 2u);
    const auto& rangers = models[1].devices.rangers;
    ASSERT_EQ(rangers.size(), 3u);
    EXPECT_EQ(rangers[0].beams.size(), 16u);
    EXPECT_NEAR(rangers[0].beams[4].y_m, 0.2, 1e-12);  // 90 deg: on the left
    EXPECT_DOUBLE_EQ(rangers[0].beams[4].yaw_deg, 90.0);
    EXPECT_DOUBLE_EQ(rangers[0].noise_sd_m, 0.01);
    EXPECT_FALSE(rangers[0].sees_pucks);
    EXPECT_EQ(rangers[1].beams.size(), 4u);
    EXPECT_DOUBLE_EQ(rangers[1].beams[0].yaw_deg, -90.0);
    EXPECT_DOUBLE_EQ(rangers[1].mount.x_m, 0.1);
    EXPECT_EQ(rangers[1].rays_per_beam, 3);
    EXPECT_TRUE(rangers[1].sees_pucks);
    EXPECT_DOUBLE_EQ(rangers[2].beams[1].yaw_deg, -10.0);
    EXPECT_DOUBLE_EQ(rangers[2].min_range_m, 0.02);
    EXPECT_TRUE(models[0].devices.rangers.empty());  // the study's robot has none

    // It runs: the ranger robot's readings, and the study robot beside it has none.
    Simulation sim(w, 1);
    const auto& read = sim.readings(0).devices.rangers;
    ASSERT_EQ(read.size(), 3u);
    EXPECT_NEAR(read[0].ranges_m[0], 1.0 - 0.15 - 0.2, 1e-4);  // r1's surface, 1 m ahead, from a beam 0.2 m out
    EXPECT_TRUE(sim.readings(1).devices.rangers.empty());
    // The viewer's cones: one per beam.
    const auto geometry = device_geometry(models[1]);
    ASSERT_EQ(geometry.size(), 3u);
    EXPECT_EQ(geometry[0].type, "ranger");
    EXPECT_EQ(geometry[2].index, 2);
    EXPECT_EQ(geometry[0].cones.size(), 16u);
}

TEST(RangerLoader, EachBadEntryIsRefusedNamingWhatIsWrong) {
    expect_error("      - {type: ranger, ring: {count: 8}, colour: red}\n", "devices[0].colour", "unknown key");
    expect_error("      - {type: ranger, ring: {count: 8}, fov_deg: 200}\n", "devices[0].fov_deg", "0 to 180");
    expect_error("      - {type: ranger, ring: {count: 8}, rays_per_beam: 2.5}\n", "devices[0].rays_per_beam", "integer");
    expect_error("      - {type: ranger, ring: {count: 8}, min_range_m: 2, max_range_m: 1}\n", "devices[0].min_range_m", "less than max_range_m");
    expect_error("      - {type: ranger, ring: {count: 8}, pose: [0, 0]}\n", "devices[0].pose", "[x_m, y_m, yaw_deg]");
    expect_error("      - {type: ranger}\n", "devices[0]", "either beams");
    expect_error("      - {type: ranger, beams: [[0, 0, 0]], ring: {count: 8}}\n", "devices[0]", "either beams");
    expect_error("      - {type: ranger, beams: [[0, 0]]}\n", "devices[0].beams[0]", "[x_m, y_m, yaw_deg]");
    expect_error("      - {type: ranger, beams: [[0, 0, 400]]}\n", "devices[0].beams[0]", "yaw_deg");
    expect_error("      - {type: ranger, ring: {count: 0}}\n", "devices[0].ring.count", "1 to 1024");
    expect_error("      - {type: ranger, ring: {count: 8, bearings_deg: [0]}}\n", "devices[0].ring", "either count");
    expect_error("      - {type: ranger, ring: {count: 8, spacing: 3}}\n", "devices[0].ring.spacing", "unknown key");
    expect_error("      - {type: ranger, ring: {count: 8}, sees_pucks: 3}\n", "devices[0].sees_pucks", "");
    expect_error("      - {type: sonar}\n", "devices[0].type", "ranger");
}

TEST(RangerWire, ReadingsReachTheClientsProxyWithEachBeamsPose) {
    RobotReadings in;
    RangerData g;
    g.ranges_m = {1.5f, 5.0f};
    g.beams = {{0.1, 0.0, 0.0}, {-0.1, 0.05, 180.0}};
    g.fov_rad = deg_to_rad(15.0);
    g.min_range_m = 0.02;
    g.max_range_m = 5.0;
    in.devices.rangers = {g, g};
    in.devices.rangers[1].ranges_m = {0.25f, 0.5f};
    troupe_lcm::robot_data_t msg{};
    encode_readings(in, msg);
    // Through the wire's own bytes, as a robot process gets it.
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
    ASSERT_EQ(msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
    troupe_lcm::robot_data_t back{};
    ASSERT_EQ(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
    const client::Readings r = client::readings_from(back);
    ASSERT_EQ(r.rangers.size(), 2u);
    const client::RangerProxy& p = r.rangers[0];
    ASSERT_EQ(p.ranges_m.size(), 2u);
    ASSERT_EQ(p.beams.size(), 2u);
    EXPECT_FLOAT_EQ(p.ranges_m[0], 1.5f);
    EXPECT_NEAR(p.beams[1].x_m, -0.1, 1e-6);
    EXPECT_NEAR(p.beams[1].y_m, 0.05, 1e-6);
    EXPECT_NEAR(p.beams[1].yaw_rad, kPi, 1e-6);
    EXPECT_NEAR(p.fov_rad, deg_to_rad(15.0), 1e-6);
    EXPECT_NEAR(p.min_range_m, 0.02, 1e-6);
    EXPECT_NEAR(p.max_range_m, 5.0, 1e-6);
    EXPECT_FLOAT_EQ(r.rangers[1].ranges_m[0], 0.25f);
    // A study robot's readings carry none.
    troupe_lcm::robot_data_t plain{};
    encode_readings(RobotReadings{}, plain);
    EXPECT_EQ(plain.rangers_count, 0);
    EXPECT_TRUE(client::readings_from(plain).rangers.empty());
}

TEST(RangerDocs, TheKeysTableOfDevicesMdIsTheKeyRows) {
    std::ifstream in(std::string(TROUPE_SOURCE_DIR) + "/docs/DEVICES.md");
    std::stringstream docs;
    docs << in.rdbuf();
    const std::string rows = markdown_rows(ranger_keys(), RangerDef{});
    EXPECT_NE(docs.str().find(rows), std::string::npos) << "docs/DEVICES.md should hold, as printed from the table:\n" << rows;
}
