// The laser against hand-computed geometry: walls at known angles, another
// robot ahead, the gap between two robots, and pucks (which it cannot see);
// and against every beam cast at every robot in crowds of random discs.
#include "devices/laser.hpp"
#include "sensor_scene.hpp"
#include "simulation.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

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

namespace {
// What the laser must read: each beam cast at the arena's walls and at every other
// robot's disc, the nearest hit, without choosing which discs a beam can meet. The
// beams' directions are the laser's own (one turned from the next).
std::vector<float> every_beam_at_every_disc(const LaserDef& laser, const SensorScene& scene, int self, const Pose2& pose) {
    const int n = laser.samples;
    const double fov = deg_to_rad(laser.fov_deg);
    const double first_rad = -fov / 2, step_rad = fov / (n - 1);
    const Vec2 origin = pose.to_world({laser.offset_m, 0.0});
    const double cr = std::cos(step_rad), sr = std::sin(step_rad);
    double dx = std::cos(pose.yaw_rad + first_rad), dy = std::sin(pose.yaw_rad + first_rad);
    std::vector<float> ranges;
    for (int j = 0; j < n; ++j) {
        const Vec2 dir{dx, dy};
        double r = ray_box_inside(origin, dir, scene.arena_width_m, scene.arena_height_m);
        for (std::size_t k = 0; k < scene.robot_positions.size(); ++k)
            if (static_cast<int>(k) != self) r = std::min(r, ray_disc(origin, dir, scene.robot_positions[k], scene.robot_radii_m[k]));
        ranges.push_back(static_cast<float>(std::min(r, laser.max_range_m)));
        const double nx = cr * dx - sr * dy, ny = sr * dx + cr * dy;
        dx = nx;
        dy = ny;
    }
    return ranges;
}

// The scene's robots as the simulation indexes them after a step: present, their largest
// radius known, in the grid.
void index_robots(SensorScene& scene) {
    scene.robot_present.assign(scene.robot_positions.size(), 1);
    scene.robot_yaws_rad.assign(scene.robot_positions.size(), 0.0);
    scene.max_robot_radius_m = *std::max_element(scene.robot_radii_m.begin(), scene.robot_radii_m.end());
    scene.robot_grid.rebuild(scene.robot_positions, scene.robot_present);
}
}  // namespace

// The laser casts a beam only at the robots whose disc it can meet (a window of beams
// from each disc's bearing and width, found without atan2 and asin for most of them).
// Whatever it leaves out must miss: in crowds of discs of many sizes, some so near that
// the laser is inside them, at every width of view, every beam reads what casting it at
// every disc reads, to the bit.
TEST(Laser, ReadsWhatEveryBeamCastAtEveryRobotReads) {
    std::mt19937_64 gen(20261225);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double side_m = 24.0;
    int scans = 0, discs_in_reach = 0, beams_on_a_robot = 0;
    for (const double fov_deg : {1.0, 45.0, 90.0, 179.0, 180.0, 181.0, 270.0, 340.0, 359.0})
        for (const int samples : {2, 3, 37, 181, 720, 4096}) {  // 4096 over 1 deg: beams finer than rough_bearing's error
            LaserDef laser;
            laser.fov_deg = fov_deg;
            laser.samples = samples;
            laser.max_range_m = 6.0;
            laser.offset_m = 0.05;
            for (int crowd = 0; crowd < 6; ++crowd) {
                SensorScene scene(side_m, side_m, laser.max_range_m, 1.0);
                const Pose2 pose{side_m / 2, side_m / 2, (2 * u(gen) - 1) * kPi};
                scene.robot_positions.push_back(pose.position());
                scene.robot_radii_m.push_back(0.15);
                for (int k = 0; k < 150; ++k) {
                    // Most within reach, a tenth so near that their disc is wide; in the last
                    // crowd, one holds the laser (every beam reads 0).
                    const double radius = 0.02 + 0.6 * u(gen) * u(gen);
                    const double dist = crowd == 5 && k == 0 ? 0.5 * radius
                                        : k % 10 == 0         ? radius * (1.001 + 2.5 * u(gen))
                                                              : 0.2 + 7.0 * u(gen);
                    // Half of them about the view (however narrow), half anywhere.
                    const double spread = k % 2 == 0 ? std::min(kPi, deg_to_rad(fov_deg) / 2 + 0.3) : kPi;
                    const double bearing = pose.yaw_rad + (2 * u(gen) - 1) * spread;
                    scene.robot_positions.push_back(pose.to_world({laser.offset_m, 0.0}) + dist * Vec2{std::cos(bearing), std::sin(bearing)});
                    scene.robot_radii_m.push_back(radius);
                    discs_in_reach += dist < laser.max_range_m + radius;
                }
                index_robots(scene);
                LaserScan scan;
                sense(laser, SenseContext{scene, 0, pose, 0.15, nullptr}, scan);
                ASSERT_EQ(scan.ranges_m, every_beam_at_every_disc(laser, scene, 0, pose))
                    << "fov " << fov_deg << " deg, " << samples << " beams, crowd " << crowd;
                ++scans;
                for (float r : scan.ranges_m) beams_on_a_robot += r > 0.0f && r < 6.0f;  // the walls are 12 m off, out of range
            }
        }
    EXPECT_EQ(scans, 9 * 6 * 6);
    EXPECT_GT(discs_in_reach, scans * 100);
    EXPECT_GT(beams_on_a_robot, scans * 10) << "the crowds stop beams";

    // A lone far disc with both edges in a narrow view of beams finer than
    // rough_bearing's error: what the window's widening is for.
    LaserDef fine;
    fine.fov_deg = 2.0;
    fine.samples = 4096;
    fine.max_range_m = 6.0;
    for (int k = 0; k < 300; ++k) {
        SensorScene scene(side_m, side_m, fine.max_range_m, 1.0);
        const Pose2 pose{side_m / 2, side_m / 2, (2 * u(gen) - 1) * kPi};
        const double bearing = pose.yaw_rad + deg_to_rad(0.6) * (2 * u(gen) - 1);
        scene.robot_positions = {pose.position(), pose.position() + 5.8 * Vec2{std::cos(bearing), std::sin(bearing)}};
        scene.robot_radii_m = {0.15, 0.04};
        index_robots(scene);
        LaserScan scan;
        sense(fine, SenseContext{scene, 0, pose, 0.15, nullptr}, scan);
        ASSERT_EQ(scan.ranges_m, every_beam_at_every_disc(fine, scene, 0, pose)) << "lone disc " << k;
    }
}
