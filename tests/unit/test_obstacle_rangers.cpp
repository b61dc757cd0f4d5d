// Obstacle Detected from rangers and bumpers (docs/CONTROLLERS.md, "Rangers
// and bumpers"): which beams and arcs count, the side they give, and a team
// of robots without a laser that forages with them in process.
#include "conditions.hpp"
#include "inprocess_trial.hpp"
#include "world_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace troupe;
using client::ControllerParams;
using client::ObstacleZone;

namespace {

// A robot without a laser, with an 8-beam ring of radius 0.06 m (ahead first, counter-clockwise), 0.25 m range.
client::Readings ring_readings() {
    client::Readings r;
    client::RangerProxy g;
    g.fov_rad = deg_to_rad(20);
    g.max_range_m = 0.25;
    for (int i = 0; i < 8; ++i) {
        const double a = deg_to_rad(45.0 * i);
        g.beams.push_back({0.06 * std::cos(a), 0.06 * std::sin(a), a});
    }
    g.ranges_m.assign(8, 0.25f);
    r.rangers.push_back(g);
    return r;
}

client::Readings with_bumper(int pressed_index) {
    client::Readings r;
    client::BumperProxy b;
    for (int i = 0; i < 4; ++i) b.segments.push_back({deg_to_rad(90.0 * i - 45), deg_to_rad(90.0 * i + 45), i == pressed_index});
    r.bumpers.push_back(b);
    return r;
}

client::Conditions sensed(const client::Readings& r, ObstacleZone zone = ObstacleZone::Path) {
    ControllerParams p;
    p.collision_avoidance.obstacle_in = zone;
    return client::sense_conditions(r, p, {});
}

}  // namespace

TEST(ObstacleFromRangers, ABeamAheadThatSeesSomethingCountsWithItsSide) {
    client::Readings r = ring_readings();
    EXPECT_FALSE(sensed(r).obstacle);  // every beam at max range: nothing seen, though 0.25 < obstacle_range_m
    r.rangers[0].ranges_m[1] = 0.1f;   // 45 deg left
    client::Conditions c = sensed(r);
    EXPECT_TRUE(c.obstacle);
    EXPECT_EQ(c.obstacle_side, +1);
    r = ring_readings();
    r.rangers[0].ranges_m[7] = 0.2f;  // 45 deg right
    c = sensed(r, ObstacleZone::FieldOfView);
    EXPECT_TRUE(c.obstacle);
    EXPECT_EQ(c.obstacle_side, -1);
}

TEST(ObstacleFromRangers, BeamsBesideAndBehindDoNotCount) {
    for (int beam : {2, 3, 4, 5, 6}) {  // 90 deg left round to 90 deg right, behind
        client::Readings r = ring_readings();
        r.rangers[0].ranges_m[static_cast<std::size_t>(beam)] = 0.05f;
        EXPECT_FALSE(sensed(r).obstacle) << "beam " << beam;
        EXPECT_FALSE(sensed(r, ObstacleZone::FieldOfView).obstacle) << "beam " << beam;
    }
}

TEST(ObstacleFromRangers, UnderThePathReadingAReturnAsideOfTheStripDoesNotCount) {
    // A Pioneer-like ring beam 45 deg left at 0.5 m: 0.45 m aside, out of the 0.20 m strip.
    client::Readings r = ring_readings();
    r.rangers[0].max_range_m = 5.0;
    r.rangers[0].ranges_m.assign(8, 5.0f);
    r.rangers[0].ranges_m[1] = 0.5f;
    EXPECT_FALSE(sensed(r).obstacle);
    EXPECT_TRUE(sensed(r, ObstacleZone::FieldOfView).obstacle);
    r.rangers[0].ranges_m[0] = 0.55f;  // ahead, under 0.6 m
    EXPECT_TRUE(sensed(r).obstacle);
    r.rangers[0].ranges_m[0] = 0.65f;  // ahead, beyond obstacle_range_m
    EXPECT_FALSE(sensed(r).obstacle);
}

TEST(ObstacleFromBumpers, APressedArcAheadCountsWithItsSideAndOneBehindDoesNot) {
    EXPECT_FALSE(sensed(with_bumper(-1)).obstacle);
    client::Conditions front = sensed(with_bumper(0));
    EXPECT_TRUE(front.obstacle);
    EXPECT_EQ(front.obstacle_side, +1);  // dead ahead: turn right, as for the laser
    client::Readings left = with_bumper(1);
    EXPECT_FALSE(sensed(left).obstacle);  // centred on 90 deg: beside, not ahead
    left.bumpers[0].segments = {{deg_to_rad(10), deg_to_rad(80), true}};
    EXPECT_EQ(sensed(left).obstacle_side, +1);
    left.bumpers[0].segments = {{deg_to_rad(-80), deg_to_rad(-10), true}};
    EXPECT_EQ(sensed(left).obstacle_side, -1);
    EXPECT_FALSE(sensed(with_bumper(2)).obstacle);  // behind: driving on leaves it
    // A puck between the paddles presses the front arc: it is what the robot came for.
    client::Readings grasping = with_bumper(0);
    grasping.gripper.break_beam = true;
    EXPECT_FALSE(sensed(grasping).obstacle);
}

TEST(ObstacleFromRangers, AStudyRobotsConditionsAreTheLasersAlone) {
    // The same laser scan with and without an empty ranger list: nothing else moves.
    client::Readings r;
    r.laser.min_angle_rad = -kPi / 2;
    r.laser.resolution_rad = kPi / 180;
    r.laser.ranges_m.assign(181, 5.0f);
    r.laser.ranges_m[100] = 0.4f;
    const client::Conditions a = sensed(r);
    r.rangers.push_back({});
    r.bumpers.push_back({});
    const client::Conditions b = sensed(r);
    EXPECT_EQ(a.obstacle, b.obstacle);
    EXPECT_EQ(a.obstacle_side, b.obstacle_side);
    EXPECT_TRUE(a.obstacle);
}

TEST(RangersAndBumpersTrial, AMixedTeamWhoseSmallRobotsHaveNoLaserForagesInProcess) {
    WorldDef w = load_world_file(std::string(TROUPE_SOURCE_DIR) + "/tests/worlds/rangers_bumpers.yaml");
    w.time_limit_s = 1200;
    const std::vector<RobotModel> models = w.models();
    ASSERT_EQ(w.robots.size(), 4u);
    ASSERT_FALSE(models[static_cast<std::size_t>(w.robots[2].model)].devices.laser);
    InProcessTrial t(w, "standard", 1);
    int ir_returns = 0, bumps = 0, sonar_returns = 0;
    t.run(-1, [&](int robot, const client::Decision&, const Trial& trial) {
        const RobotReadings& r = trial.sim().readings(robot);
        for (const RangerData& g : r.devices.rangers)
            for (std::size_t i = 0; i < g.ranges_m.size(); ++i)
                if (g.ranges_m[i] < g.max_range_m) (robot >= 2 ? ir_returns : sonar_returns) += 1;
        for (const BumperData& b : r.devices.bumpers)
            for (std::uint8_t p : b.pressed) bumps += p;
    });
    EXPECT_GT(sonar_returns, 0);
    EXPECT_GT(ir_returns, 0);
    EXPECT_GT(bumps, 0);
    std::vector<int> deposits(4, 0);
    for (const auto& d : t.sim().deposits()) ++deposits[static_cast<std::size_t>(d.robot)];
    // Every robot brings pucks home, the small ones with no laser among them.
    for (int i = 0; i < 4; ++i) EXPECT_GT(deposits[static_cast<std::size_t>(i)], 0) << w.robots[static_cast<std::size_t>(i)].name;
    EXPECT_EQ(t.trial().end_reason(), TrialEnd::AllPucksHome);
}
