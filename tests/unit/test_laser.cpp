// The laser against hand-computed geometry: walls at known angles, another
// robot ahead, the gap between two robots, and pucks (which it cannot see).
#include "simulation.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace troupe;

namespace {
constexpr int kAhead = 90;  // 181 beams over 180 deg: beam 90 looks straight ahead, 1 deg apart

float beam(const Simulation& sim, int robot, int index) {
    return sim.readings(robot).laser.ranges_m[static_cast<std::size_t>(index)];
}
}  // namespace

TEST(Laser, ScanGeometryMatchesTheWorldDefinition) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    Simulation sim(w, 1);
    const LaserScan& scan = sim.readings(0).laser;
    ASSERT_EQ(scan.ranges_m.size(), 181u);
    EXPECT_NEAR(scan.min_angle_rad, -kPi / 2, 1e-12);
    EXPECT_NEAR(scan.resolution_rad, deg_to_rad(1.0), 1e-12);
    EXPECT_DOUBLE_EQ(scan.max_range_m, 8.0);
}

TEST(Laser, RangeToAWallStraightAheadAndAtAnAngle) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    Simulation sim(w, 1);
    EXPECT_NEAR(beam(sim, 0, kAhead), 5.0, 1e-4);
    EXPECT_NEAR(beam(sim, 0, kAhead + 30), 5.0 / std::cos(deg_to_rad(30)), 1e-4);  // 30 deg left
    EXPECT_NEAR(beam(sim, 0, kAhead - 60), 5.0 / std::cos(deg_to_rad(30)), 1e-4);  // 60 deg right: floor wall y=0
    EXPECT_NEAR(beam(sim, 0, 0), 5.0, 1e-4);  // straight right
}

TEST(Laser, FarWallReadsMaxRange) {
    WorldDef w = test::bare_world(20);
    test::add_robot(w, "r0", 2, 10, 0);
    Simulation sim(w, 1);
    EXPECT_FLOAT_EQ(beam(sim, 0, kAhead), 8.0f);
}

TEST(Laser, RangeToAnotherRobotIsToItsNearSurface) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 2, 5, 0);
    test::add_robot(w, "r1", 5, 5, 0);
    Simulation sim(w, 1);
    EXPECT_NEAR(beam(sim, 0, kAhead), 3.0 - 0.15, 1e-4);
    // r1 sees r0 behind it only if it looks back; its own body is never in its scan.
    EXPECT_NEAR(beam(sim, 1, kAhead), 5.0, 1e-4);
}

TEST(Laser, BeamPassesThroughTheGapBetweenTwoRobots) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 2, 5, 0);
    test::add_robot(w, "left", 5, 5.4, 0);
    test::add_robot(w, "right", 5, 4.6, 0);
    Simulation sim(w, 1);
    EXPECT_FLOAT_EQ(beam(sim, 0, kAhead), 8.0f);  // the gap is 0.5 m wide; the wall at x=10 is 8 m off
    // The beam aimed at the left robot's centre stops at its surface.
    const int at_left = kAhead + static_cast<int>(std::lround(rad_to_deg(std::atan2(0.4, 3.0))));
    const double bearing = deg_to_rad(at_left - kAhead);
    const Vec2 dir{std::cos(bearing), std::sin(bearing)};
    EXPECT_NEAR(beam(sim, 0, at_left), ray_disc({2, 5}, dir, {5, 5.4}, 0.15), 1e-4);
}

TEST(Laser, PucksAreBelowTheScanPlane) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    test::add_puck(w, 6, 5, Colour::Red);
    Simulation sim(w, 1);
    EXPECT_NEAR(beam(sim, 0, kAhead), 5.0, 1e-4);
}

TEST(Laser, InteriorWallsReflect) {
    WorldDef w = test::bare_world();
    w.walls.push_back({{7, 0}, {7, 10}});
    test::add_robot(w, "r0", 5, 5, 0);
    Simulation sim(w, 1);
    EXPECT_NEAR(beam(sim, 0, kAhead), 2.0, 1e-4);
}

TEST(Laser, NoiseIsSeededAndBounded) {
    WorldDef w = test::bare_world();
    w.laser.noise_sd_m = 0.05;
    test::add_robot(w, "r0", 5, 5, 0);
    Simulation a(w, 3), b(w, 3), c(w, 4);
    EXPECT_EQ(a.readings(0).laser.ranges_m, b.readings(0).laser.ranges_m);
    EXPECT_NE(a.readings(0).laser.ranges_m, c.readings(0).laser.ranges_m);
    for (float r : a.readings(0).laser.ranges_m) {
        EXPECT_GE(r, 0.0f);
        EXPECT_LE(r, 8.0f);
    }
}
