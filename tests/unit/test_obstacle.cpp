// Obstacle Detected and the jam it caused (docs/CONTROLLERS.md, "The jam"):
// which laser returns count, a robot flanked by a wall and a robot at every
// heading, and the trial of the stall report that froze under the literal
// reading and now brings every puck home.
#include "conditions.hpp"
#include "inprocess_trial.hpp"
#include "lcm_codec.hpp"
#include "test_worlds.hpp"
#include "world_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace troupe;
using client::ControllerParams;
using client::ObstacleZone;

namespace {

client::Readings one_return(double bearing_deg, float range_m) {
    client::Readings r;
    r.laser.min_angle_rad = -kPi / 2;
    r.laser.resolution_rad = kPi / 180;
    r.laser.ranges_m.assign(181, 5.0f);
    r.laser.ranges_m[static_cast<std::size_t>(90 + bearing_deg)] = range_m;
    return r;
}

bool obstacle(const client::Readings& r, ObstacleZone zone) {
    ControllerParams p;
    p.collision_avoidance.obstacle_in = zone;
    return client::sense_conditions(r, p, {}).obstacle;
}

// What robot a's controller would see at a heading: the core's laser, through the wire.
client::Readings seen_at(Simulation& sim, double heading_rad) {
    const Pose2 at = sim.robot_pose(0);
    EXPECT_TRUE(sim.set_robot_pose(0, {at.x_m, at.y_m, heading_rad}));
    troupe_lcm::robot_data_t msg{};
    encode_readings(sim.readings(0), msg);
    return client::readings_from(msg);
}

}  // namespace

TEST(ObstacleDetected, InThePathOnlyReturnsAheadWithinTheBodysStripCount) {
    // Ahead at 0.5 m: in the way under both readings.
    EXPECT_TRUE(obstacle(one_return(0, 0.5f), ObstacleZone::Path));
    EXPECT_TRUE(obstacle(one_return(0, 0.5f), ObstacleZone::FieldOfView));
    // 20 degrees off at 0.5 m: 0.17 m from the line ahead, inside the 0.20 m strip.
    EXPECT_TRUE(obstacle(one_return(20, 0.5f), ObstacleZone::Path));
    // 45 degrees off at 0.5 m: 0.35 m aside, clear of the body's path.
    EXPECT_FALSE(obstacle(one_return(45, 0.5f), ObstacleZone::Path));
    EXPECT_TRUE(obstacle(one_return(45, 0.5f), ObstacleZone::FieldOfView));
    // Beside the robot (90 degrees), even close: not ahead of it.
    EXPECT_FALSE(obstacle(one_return(-90, 0.2f), ObstacleZone::Path));
    EXPECT_TRUE(obstacle(one_return(-90, 0.2f), ObstacleZone::FieldOfView));
    // Close and a little aside: 60 degrees at 0.2 m is 0.17 m aside, in the strip.
    EXPECT_TRUE(obstacle(one_return(60, 0.2f), ObstacleZone::Path));
    // Nothing under 0.6 m: no obstacle either way.
    EXPECT_FALSE(obstacle(one_return(0, 0.7f), ObstacleZone::Path));
    EXPECT_FALSE(obstacle(one_return(0, 0.7f), ObstacleZone::FieldOfView));
}

TEST(ObstacleDetected, ARobotFlankedByAWallAndARobotHasFreeHeadingsOnlyUnderThePathReading) {
    // robot3 of the reported jam: 0.59 m from the west wall, robot0 0.74 m to its east
    // (0.59 m from centre to robot0's surface). Both are within 0.6 m of its laser.
    WorldDef w = test::bare_world(8.75);
    test::add_robot(w, "robot3", 0.59, 3.35, 0.0);
    test::add_robot(w, "robot0", 1.33, 3.35, 0.0);
    Simulation sim(w, 1);
    int blocked_fov = 0, blocked_path = 0;
    const int headings = 72;
    for (int k = 0; k < headings; ++k) {
        const client::Readings r = seen_at(sim, -kPi + 2 * kPi * k / headings);
        blocked_fov += obstacle(r, ObstacleZone::FieldOfView);
        blocked_path += obstacle(r, ObstacleZone::Path);
    }
    // Turning in place (Collision Avoidance) can never clear the literal condition...
    EXPECT_EQ(blocked_fov, headings);
    // ...while facing along the wall (north or south) the way ahead is free.
    EXPECT_LT(blocked_path, headings / 2);
    EXPECT_FALSE(obstacle(seen_at(sim, kPi / 2), ObstacleZone::Path));
    EXPECT_FALSE(obstacle(seen_at(sim, -kPi / 2), ObstacleZone::Path));
}

TEST(ObstacleDetected, TheReportedEnv1TrialFrozeUnderTheLiteralReadingAndNowFinishes) {
    // env1, Standard, the seed of the stall report: 13 pucks home by 241 s, then none for hours.
    WorldDef w = load_world_file(std::string(TROUPE_SOURCE_DIR) + "/worlds/env1.yaml");
    w.time_limit_s = 3600;
    const std::uint64_t seed = 5479367222201256685ULL;
    ControllerParams literal;
    literal.collision_avoidance.obstacle_in = ObstacleZone::FieldOfView;
    InProcessTrial before(w, "standard", seed, literal);
    before.run();
    EXPECT_EQ(before.trial().end_reason(), TrialEnd::TimeLimit);
    EXPECT_EQ(before.sim().deposits().size(), 13u);
    EXPECT_TRUE(before.trial().stats().stalled(w.time_step_s));
    InProcessTrial after(w, "standard", seed);
    after.run();
    EXPECT_EQ(after.trial().end_reason(), TrialEnd::AllPucksHome);
    EXPECT_FALSE(after.trial().stats().stalled(w.time_step_s));
}
