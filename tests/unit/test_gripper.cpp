// The gripper: timings, break-beam, grasp, carry, release outside home,
// deposit inside home, and a carried puck taken away.
#include "devices/gripper.hpp"
#include "simulation.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

using namespace troupe;

namespace {
// Robot at (5,5) facing +x; body radius 0.15, so the beam zone spans x in [5.15, 5.27].
WorldDef puck_ahead(double puck_x) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    test::add_puck(w, puck_x, 5, Colour::Red);
    return w;
}

void act(Simulation& sim, GripperAction a, int steps = 1, double forward = 0.0, double turn = 0.0) {
    for (int i = 0; i < steps; ++i) {
        sim.set_command(0, {forward, turn, i == 0 ? a : GripperAction::None});
        sim.step();
    }
}

const GripperData& gripper(const Simulation& sim) { return sim.readings(0).gripper; }
}  // namespace

TEST(GripperModel, MotionsTakeTheirStepsAndReverse) {
    GripperModel g(3, 2);
    EXPECT_EQ(g.paddles(), PaddleState::Open);
    g.step(GripperAction::Close);
    EXPECT_EQ(g.paddles(), PaddleState::Moving);
    g.step(GripperAction::None);
    const GripperEvents done = g.step(GripperAction::None);
    EXPECT_TRUE(done.closed_now);
    EXPECT_EQ(g.paddles(), PaddleState::Closed);
    g.step(GripperAction::Lift);
    EXPECT_EQ(g.lift(), LiftState::Moving);
    g.step(GripperAction::None);
    EXPECT_TRUE(g.closed_and_raised());
    const GripperEvents open = g.step(GripperAction::Open);
    EXPECT_TRUE(open.opening_now);
    g.step(GripperAction::Close);  // reverses mid-way
    g.step(GripperAction::None);
    EXPECT_EQ(g.paddles(), PaddleState::Closed);
}

TEST(GripperModel, StopFreezesAMotion) {
    GripperModel g(3, 3);
    g.step(GripperAction::Close);
    g.step(GripperAction::Stop);
    g.step(GripperAction::None);
    EXPECT_EQ(g.paddles(), PaddleState::Moving);
}

TEST(Gripper, BreakBeamSeesAPuckBetweenThePaddlesOnly) {
    EXPECT_TRUE(gripper(Simulation(puck_ahead(5.21), 1)).break_beam);
    EXPECT_FALSE(gripper(Simulation(puck_ahead(5.5), 1)).break_beam);
}

TEST(Gripper, ClosingOnAPuckGraspsIt) {
    Simulation sim(puck_ahead(5.21), 1);
    act(sim, GripperAction::Close);
    EXPECT_EQ(gripper(sim).paddles, PaddleState::Moving);
    EXPECT_EQ(gripper(sim).stored, 0);
    act(sim, GripperAction::None, 2);  // 0.3 s = 3 steps in all
    EXPECT_EQ(gripper(sim).paddles, PaddleState::Closed);
    EXPECT_EQ(gripper(sim).stored, 1);
    EXPECT_TRUE(gripper(sim).break_beam);
    EXPECT_EQ(sim.puck_status(0), PuckStatus::Carried);
    EXPECT_TRUE(sim.readings(0).blobfinder.blobs.empty());  // the carried puck is not reported
}

TEST(Gripper, ClosingOnNothingLeavesAClosedEmptyGripper) {
    Simulation sim(puck_ahead(6.0), 1);
    act(sim, GripperAction::Close, 3);
    EXPECT_EQ(gripper(sim).paddles, PaddleState::Closed);
    EXPECT_EQ(gripper(sim).stored, 0);
    EXPECT_FALSE(gripper(sim).break_beam);
    EXPECT_EQ(sim.puck_status(0), PuckStatus::InArena);
}

TEST(Gripper, ACarriedPuckMovesWithTheRobot) {
    Simulation sim(puck_ahead(5.21), 1);
    act(sim, GripperAction::Close, 3);
    act(sim, GripperAction::Lift, 3);
    EXPECT_EQ(gripper(sim).lift, LiftState::Up);
    act(sim, GripperAction::None, 20, 0.3, 0.2);
    const Pose2 robot = sim.robot_pose(0);
    EXPECT_GT(robot.x_m, 5.4);
    const Vec2 expected = robot.to_world({0.15 + 0.05 + 0.005, 0});
    EXPECT_NEAR(sim.puck_pose(0).x_m, expected.x(), 1e-5);
    EXPECT_NEAR(sim.puck_pose(0).y_m, expected.y(), 1e-5);
}

TEST(Gripper, ReleaseOutsideHomeLeavesThePuckInTheArena) {
    Simulation sim(puck_ahead(5.21), 1);
    act(sim, GripperAction::Close, 3);
    act(sim, GripperAction::Open, 3);
    EXPECT_EQ(gripper(sim).paddles, PaddleState::Open);
    EXPECT_EQ(gripper(sim).stored, 0);
    EXPECT_EQ(sim.puck_status(0), PuckStatus::InArena);
    EXPECT_TRUE(sim.deposits().empty());
    EXPECT_NEAR(sim.puck_pose(0).x_m, 5.205, 0.02);
}

TEST(Gripper, ReleaseInsideHomeDepositsAndRemovesThePuck) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 0.7, 5, kPi);  // facing the left wall, inside home (x < 1)
    test::add_puck(w, 0.49, 5, Colour::Green);
    Simulation sim(w, 1);
    ASSERT_TRUE(gripper(sim).break_beam);
    act(sim, GripperAction::Close, 3);
    act(sim, GripperAction::Open, 1);
    EXPECT_EQ(sim.puck_status(0), PuckStatus::Home);
    ASSERT_EQ(sim.deposits().size(), 1u);
    EXPECT_EQ(sim.deposits()[0].colour, Colour::Green);
    EXPECT_EQ(sim.deposits()[0].robot, 0);
    EXPECT_EQ(sim.deposits()[0].step, 3);
    EXPECT_EQ(sim.metric().home(Colour::Green), 1);
    EXPECT_DOUBLE_EQ(sim.metric().util_final(), 100.0);  // no reds: PropRed = 1
    EXPECT_TRUE(sim.finished());
    EXPECT_EQ(sim.end_reason(), EndReason::AllPucksHome);
}

TEST(Gripper, APuckTakenFromTheGripperLeavesItClosedAndEmpty) {
    Simulation sim(puck_ahead(5.21), 1);
    act(sim, GripperAction::Close, 3);
    ASSERT_EQ(gripper(sim).stored, 1);
    ASSERT_TRUE(sim.set_puck_pose(0, {8, 8, 0}));
    EXPECT_EQ(gripper(sim).stored, 0);
    EXPECT_EQ(gripper(sim).paddles, PaddleState::Closed);
    EXPECT_FALSE(gripper(sim).break_beam);
    EXPECT_EQ(sim.puck_status(0), PuckStatus::InArena);
}

TEST(Motion, CommandsAreClampedAndNanIsStopped) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    Simulation sim(w, 1);
    EXPECT_TRUE(sim.set_command(0, {10.0, 0.0, GripperAction::None}));
    sim.step();
    EXPECT_NEAR(sim.robot_pose(0).x_m, 5.0 + 0.5 * 0.1, 1e-3);  // max_speed_mps 0.5
    EXPECT_TRUE(sim.set_command(0, {std::nan(""), 0.0, GripperAction::None}));
    sim.step();
    EXPECT_NEAR(sim.readings(0).position2d.vx_mps, 0.0, 1e-6);
}

TEST(Motion, OdometryIsRelativeToTheStartPoseAndStallIsReportedAtAWall) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 9.5, 5, 0);
    Simulation sim(w, 1);
    for (int i = 0; i < 30; ++i) {
        sim.set_command(0, {0.3, 0.0, GripperAction::None});
        sim.step();
    }
    EXPECT_NEAR(sim.readings(0).position2d.odometry.x_m, 10.0 - 0.15 - 9.5, 0.02);
    EXPECT_TRUE(sim.readings(0).position2d.stall);
    EXPECT_NEAR(sim.readings(0).gps.x_m, 10.0 - 0.15, 0.02);
}

// Found by the fuzzers (tests/fuzz/corpus/fuzz_server_messages/set-pose-huge-yaw): a finite
// but huge heading reached Box2D as an infinite float, and every reading turned NaN.
TEST(Motion, AnyFiniteHeadingIsWrappedBeforeTheBodyTakesIt) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    Simulation sim(w, 1);
    ASSERT_TRUE(sim.set_robot_pose(0, {5, 5, 1e300}));
    EXPECT_TRUE(std::isfinite(sim.robot_pose(0).yaw_rad));
    EXPECT_LE(std::abs(sim.robot_pose(0).yaw_rad), kPi + 1e-6);
    for (float r : sim.readings(0).laser.ranges_m) ASSERT_TRUE(std::isfinite(r));
    EXPECT_EQ(sim.add_robot({"r1", {3, 3, -1e300}}), 1);
    sim.step();
    EXPECT_TRUE(std::isfinite(sim.robot_pose(1).yaw_rad));
}
