// The fiducial finder against hand-computed geometry: a beacon at a known
// range and bearing, the field-of-view edge, the range limits, a wall and a
// robot that hide a beacon, a robot read by its fiducial_id with its relative
// heading, the finder's pose on the body, seeded noise; and beacons, which
// have no body: robots drive through them, the laser does not see them and
// the state hash does not change.
#include "devices/sense_devices.hpp"
#include "simulation.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace troupe;

namespace {

// A world whose robots are of a model "finder" with one fiducial finder (the default model's devices too).
WorldDef finder_world(const FiducialDef& f = {}) {
    WorldDef w = test::bare_world();
    RobotModel m;
    m.name = "finder";
    m.devices.fiducials.push_back(f);
    w.robot_models.push_back(m);
    return w;
}

void add_finder(WorldDef& w, const std::string& name, double x, double y, double yaw_deg, int fiducial_id = 0) {
    RobotDef r{name, {x, y, deg_to_rad(yaw_deg)}, 1, fiducial_id};
    w.robots.push_back(r);
}

// A beacon at range and bearing (degrees) from (x, y) in the world frame.
void add_beacon(WorldDef& w, int id, double x, double y, double range_m, double angle_deg) {
    const double a = deg_to_rad(angle_deg);
    w.beacons.push_back({id, x + range_m * std::cos(a), y + range_m * std::sin(a)});
}

const std::vector<FiducialItem>& items(const Simulation& sim, int robot = 0) {
    return sim.readings(robot).devices.fiducials.at(0).items;
}

}  // namespace

TEST(Fiducial, BeaconAtAKnownRangeAndBearing) {
    WorldDef w = finder_world();
    add_finder(w, "r0", 5, 5, 0);
    add_beacon(w, 7, 5, 5, 2.0, 30);
    Simulation sim(w, 1);
    ASSERT_EQ(sim.readings(0).devices.fiducials.size(), 1u);
    ASSERT_EQ(items(sim).size(), 1u);
    const FiducialItem& b = items(sim)[0];
    EXPECT_EQ(b.id, 7);
    EXPECT_EQ(b.kind, FiducialKind::Beacon);
    EXPECT_NEAR(b.range_m, 2.0, 1e-12);
    EXPECT_NEAR(b.bearing_rad, deg_to_rad(30), 1e-12);
    EXPECT_EQ(b.orientation_rad, 0.0);
    // The reading carries the finder's configuration.
    EXPECT_EQ(sim.readings(0).devices.fiducials[0].max_range_m, 5.0);
    EXPECT_NEAR(sim.readings(0).devices.fiducials[0].fov_rad, kPi, 1e-12);
}

TEST(Fiducial, BearingIsInTheRobotsFrameCounterClockwisePositive) {
    FiducialDef all_round;
    all_round.fov_deg = 360;  // the two abeam lie on a 180 deg field's very edges
    WorldDef w = finder_world(all_round);
    add_finder(w, "r0", 5, 5, 90);  // facing +y
    w.beacons.push_back({1, 5, 7});    // straight ahead
    w.beacons.push_back({2, 3.5, 5});  // to its left (west), 1.5 m
    w.beacons.push_back({3, 6, 5});    // to its right (east), 1 m
    Simulation sim(w, 1);
    ASSERT_EQ(items(sim).size(), 3u);  // (the body's heading is a float: 1e-6 of slack)
    // Nearest first: 3 (1 m), 2 (1.5 m), 1 (2 m).
    EXPECT_EQ(items(sim)[0].id, 3);
    EXPECT_NEAR(items(sim)[0].bearing_rad, -kPi / 2, 1e-6);
    EXPECT_EQ(items(sim)[1].id, 2);
    EXPECT_NEAR(items(sim)[1].bearing_rad, kPi / 2, 1e-6);
    EXPECT_NEAR(items(sim)[1].range_m, 1.5, 1e-6);
    EXPECT_EQ(items(sim)[2].id, 1);
    EXPECT_NEAR(items(sim)[2].bearing_rad, 0.0, 1e-6);
    EXPECT_NEAR(items(sim)[2].range_m, 2.0, 1e-6);
}

TEST(Fiducial, FieldOfViewEdge) {
    FiducialDef f;
    f.fov_deg = 90;
    auto seen = [&](double angle_deg) {
        WorldDef w = finder_world(f);
        add_finder(w, "r0", 5, 5, 0);
        add_beacon(w, 1, 5, 5, 2.0, angle_deg);
        return Simulation(w, 1).readings(0).devices.fiducials[0].items.size();
    };
    EXPECT_EQ(seen(44), 1u);
    EXPECT_EQ(seen(-44), 1u);
    EXPECT_EQ(seen(46), 0u);
    EXPECT_EQ(seen(-46), 0u);
    EXPECT_EQ(seen(180), 0u);
    f.fov_deg = 360;  // all round: behind it too
    EXPECT_EQ(seen(180), 1u);
    EXPECT_EQ(seen(-135), 1u);
}

TEST(Fiducial, RangeLimits) {
    FiducialDef f;
    f.min_range_m = 1.0;
    f.max_range_m = 3.0;
    auto seen = [&](double range_m) {
        WorldDef w = finder_world(f);
        add_finder(w, "r0", 5, 5, 0);
        add_beacon(w, 1, 5, 5, range_m, 0);
        return Simulation(w, 1).readings(0).devices.fiducials[0].items.size();
    };
    EXPECT_EQ(seen(0.99), 0u);
    EXPECT_EQ(seen(1.01), 1u);
    EXPECT_EQ(seen(2.99), 1u);
    EXPECT_EQ(seen(3.01), 0u);
}

TEST(Fiducial, AnInteriorWallHidesABeaconUnlessOcclusionIsOff) {
    FiducialDef f;
    WorldDef w = finder_world(f);
    add_finder(w, "r0", 5, 5, 0);
    w.walls.push_back({{6, 4}, {6, 6}});  // across the line of sight at x = 6
    w.beacons.push_back({1, 7, 5});       // behind the wall
    w.beacons.push_back({2, 7, 8});       // the line to it passes above the wall's end (y = 6.5 at x = 6)
    Simulation sim(w, 1);
    ASSERT_EQ(items(sim).size(), 1u);
    EXPECT_EQ(items(sim)[0].id, 2);
    f.occlusion = false;
    w.robot_models[0].devices.fiducials[0] = f;
    EXPECT_EQ(items(Simulation(w, 1)).size(), 2u);
}

TEST(Fiducial, ARobotIsSeenByItsFiducialIdWithItsRelativeHeading) {
    WorldDef w = finder_world();
    add_finder(w, "r0", 2, 5, 0);
    add_finder(w, "r1", 4, 5, 90, 42);  // 2 m ahead, facing +y
    add_finder(w, "r2", 2, 3, 180);     // 2 m to r0's right, facing -x; no fiducial_id: its index + 1
    Simulation sim(w, 1);
    ASSERT_EQ(items(sim).size(), 2u);
    for (const FiducialItem& it : items(sim)) EXPECT_EQ(it.kind, FiducialKind::Robot);
    // Both 2 m away: the lower id comes first.
    const FiducialItem& r2 = items(sim)[0];
    const FiducialItem& r1 = items(sim)[1];
    EXPECT_EQ(r1.id, 42);
    EXPECT_NEAR(r1.range_m, 2.0, 1e-6);
    EXPECT_NEAR(r1.bearing_rad, 0.0, 1e-6);
    EXPECT_NEAR(r1.orientation_rad, kPi / 2, 1e-6);
    EXPECT_EQ(r2.id, 3);
    EXPECT_NEAR(r2.range_m, 2.0, 1e-6);
    EXPECT_NEAR(r2.bearing_rad, -kPi / 2, 1e-6);
    EXPECT_NEAR(std::abs(r2.orientation_rad), kPi, 1e-6);
    // r1, facing +y, has r0 90 deg to its left, facing 90 deg to its right; r2 lies behind it
    // (135 deg to its left, outside its 180 deg), and it never reports itself.
    ASSERT_EQ(items(sim, 1).size(), 1u);
    EXPECT_EQ(items(sim, 1)[0].id, 1);
    EXPECT_NEAR(items(sim, 1)[0].bearing_rad, kPi / 2, 1e-6);
    EXPECT_NEAR(items(sim, 1)[0].orientation_rad, -kPi / 2, 1e-6);
}

TEST(Fiducial, ARobotHidesABeaconBehindItButNotItself) {
    FiducialDef f;
    WorldDef w = finder_world(f);
    add_finder(w, "r0", 2, 5, 0);
    add_finder(w, "r1", 4, 5, 0);  // between r0 and the beacon
    w.beacons.push_back({9, 6, 5});
    Simulation sim(w, 1);
    ASSERT_EQ(items(sim).size(), 1u);
    EXPECT_EQ(items(sim)[0].id, 2);
    EXPECT_EQ(items(sim)[0].kind, FiducialKind::Robot);
    f.occlusion = false;
    w.robot_models[0].devices.fiducials[0] = f;
    Simulation open(w, 1);
    ASSERT_EQ(items(open).size(), 2u);  // nearest first
    EXPECT_EQ(items(open)[0].id, 2);
    EXPECT_NEAR(items(open)[0].range_m, 2.0, 1e-6);
    EXPECT_EQ(items(open)[1].id, 9);
    EXPECT_EQ(items(open)[1].kind, FiducialKind::Beacon);
    EXPECT_NEAR(items(open)[1].range_m, 4.0, 1e-12);
}

TEST(Fiducial, RangeAndBearingAreFromTheFindersPoseOnTheBody) {
    FiducialDef f;
    f.mount = {0.1, 0.0, 90.0};  // 0.1 m ahead of the centre, looking left
    WorldDef w = finder_world(f);
    add_finder(w, "r0", 5, 5, 0);
    w.beacons.push_back({4, 5.1, 7});  // 2 m straight along the finder's heading
    Simulation sim(w, 1);
    ASSERT_EQ(items(sim).size(), 1u);
    EXPECT_NEAR(items(sim)[0].range_m, 2.0, 1e-12);
    EXPECT_NEAR(items(sim)[0].bearing_rad, 0.0, 1e-12);
    const std::vector<DeviceGeometry> g = device_geometry(w.models()[1]);
    ASSERT_EQ(g.size(), 1u);
    EXPECT_EQ(g[0].type, "fiducial");
    ASSERT_EQ(g[0].cones.size(), 1u);
    EXPECT_DOUBLE_EQ(g[0].cones[0].x_m, 0.1);
    EXPECT_NEAR(g[0].cones[0].yaw_rad, kPi / 2, 1e-12);
    EXPECT_NEAR(g[0].cones[0].fov_rad, kPi, 1e-12);
    EXPECT_DOUBLE_EQ(g[0].cones[0].max_range_m, 5.0);
}

TEST(Fiducial, TwoFindersOnOneModelReadInItsOrder) {
    FiducialDef front, rear;
    rear.mount.yaw_deg = 180;
    rear.fov_deg = 90;
    WorldDef w = finder_world(front);
    w.robot_models[0].devices.fiducials.push_back(rear);
    add_finder(w, "r0", 5, 5, 0);
    w.beacons.push_back({1, 7, 5});
    w.beacons.push_back({2, 3, 5});
    Simulation sim(w, 1);
    const auto& f = sim.readings(0).devices.fiducials;
    ASSERT_EQ(f.size(), 2u);
    ASSERT_EQ(f[0].items.size(), 1u);
    EXPECT_EQ(f[0].items[0].id, 1);
    ASSERT_EQ(f[1].items.size(), 1u);
    EXPECT_EQ(f[1].items[0].id, 2);
    EXPECT_NEAR(f[1].items[0].bearing_rad, 0.0, 1e-12);
    const std::vector<DeviceGeometry> g = device_geometry(w.models()[1]);
    ASSERT_EQ(g.size(), 2u);
    EXPECT_EQ(g[1].index, 1);
}

TEST(Fiducial, ARobotThatJoinsIsReadAsItsIndexPlusOne) {
    WorldDef w = finder_world();
    add_finder(w, "r0", 2, 5, 0);
    Simulation sim(w, 1);
    EXPECT_TRUE(items(sim).empty());
    ASSERT_EQ(sim.add_robot({"late", {4, 5, 0}, 1}), 1);
    sim.step();
    ASSERT_EQ(items(sim).size(), 1u);
    EXPECT_EQ(items(sim)[0].id, 2);
    EXPECT_NEAR(items(sim)[0].range_m, 2.0, 1e-3);
}

TEST(Fiducial, NoiseIsSeededFromItsOwnStreamAndZeroNoiseIsExact) {
    FiducialDef f;
    f.range_noise_sd_m = 0.05;
    f.bearing_noise_sd_deg = 2.0;
    f.fov_deg = 360;
    WorldDef w = finder_world(f);
    add_finder(w, "r0", 5, 5, 0);
    for (int k = 0; k < 40; ++k) add_beacon(w, k + 1, 5, 5, 1.0 + 0.08 * k, 9.0 * k);
    Simulation a(w, 3), b(w, 3), c(w, 4);
    ASSERT_EQ(items(a).size(), 40u);
    ASSERT_EQ(items(c).size(), 40u);
    int differ = 0;
    double sum_dr = 0, sum_dr2 = 0;
    for (std::size_t i = 0; i < 40; ++i) {
        EXPECT_EQ(items(a)[i].id, items(b)[i].id);
        EXPECT_EQ(items(a)[i].range_m, items(b)[i].range_m);
        EXPECT_EQ(items(a)[i].bearing_rad, items(b)[i].bearing_rad);
        if (items(a)[i].range_m != items(c)[i].range_m) ++differ;
        if (i > 0) {
            EXPECT_LE(items(a)[i - 1].range_m, items(a)[i].range_m);  // nearest first, as reported
        }
        const int k = items(a)[i].id - 1;
        const double dr = items(a)[i].range_m - (1.0 + 0.08 * k);
        const double db = wrap_angle(items(a)[i].bearing_rad - wrap_angle(deg_to_rad(9.0 * k)));
        EXPECT_LT(std::abs(dr), 5 * 0.05);
        EXPECT_LT(std::abs(db), 5 * deg_to_rad(2.0));
        sum_dr += dr;
        sum_dr2 += dr * dr;
    }
    EXPECT_GT(differ, 30);
    const double sd = std::sqrt(sum_dr2 / 40 - (sum_dr / 40) * (sum_dr / 40));
    EXPECT_GT(sd, 0.02);
    EXPECT_LT(sd, 0.1);
    // Its own stream: a noiseless finder draws nothing, and the noisy one is named after its index and robot.
    EXPECT_FALSE(make_device_streams(finder_world().robot_models[0].devices, 3, "r0").fiducials.at(0).has_value());
    EXPECT_TRUE(make_device_streams(w.robot_models[0].devices, 3, "r0").fiducials.at(0).has_value());
}

TEST(Beacons, HaveNoBodyRobotsDriveThroughThemAndTheLaserDoesNotSeeThem) {
    WorldDef plain = test::bare_world();
    test::add_robot(plain, "r0", 2, 5, 0);
    WorldDef with = plain;
    with.beacons.push_back({1, 3, 5});    // on the robot's path, 1 m ahead
    with.beacons.push_back({2, 2.5, 5});  // and right at its front
    Simulation a(plain, 5), b(with, 5);
    EXPECT_EQ(a.readings(0).laser.ranges_m, b.readings(0).laser.ranges_m);
    EXPECT_EQ(a.state_hash(), b.state_hash());
    for (int k = 0; k < 40; ++k) {
        a.set_command(0, {0.5, 0.0});
        b.set_command(0, {0.5, 0.0});
        a.step();
        b.step();
    }
    EXPECT_GT(b.robot_pose(0).x_m, 3.5);  // through both
    EXPECT_EQ(a.state_hash(), b.state_hash());
    EXPECT_EQ(a.readings(0).laser.ranges_m, b.readings(0).laser.ranges_m);
}
