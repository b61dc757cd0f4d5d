// World events: the events: list of a world file (and its errors), and what
// each event does to a trial, at the step it names.
#include "test_worlds.hpp"
#include "trial.hpp"
#include "world_loader.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace troupe;

namespace {

const std::string kWorld = R"(name: w
time_limit_s: 100
arena: {width_m: 10, height_m: 10}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 10}
pucks:
  list:
    - {x_m: 5, y_m: 5, colour: red}
    - {x_m: 6, y_m: 6, colour: green}
robots:
  - {name: r0, x_m: 8, y_m: 4, heading_deg: 180}
  - {name: r1, x_m: 8, y_m: 6, heading_deg: 180}
)";

WorldDef with_events(const std::string& events) { return load_world_text(kWorld + "events:\n" + events, "w.yaml"); }

std::string error_of(const std::string& events) {
    try {
        with_events(events);
    } catch (const WorldFileError& e) {
        return e.what();
    }
    return "";
}

// Two steps of nothing, so that step 1's events have been applied.
void run_to(Trial& t, std::int64_t step) {
    t.start();
    while (t.step_index() < step) t.step();
}

}  // namespace

TEST(WorldEventsFile, EveryKindLoadsWithItsStep) {
    const WorldDef w = with_events(R"(  - {at_s: 1, event: robot_fail, robot: r0, mode: kill}
  - {at_s: 2, event: robot_recover, robot: r0}
  - {at_step: 30, event: robot_join, robot: r2, to: start_line}
  - {at_s: 4, event: robot_fail, robot: r2}
  - {at_s: 5, event: puck_move, pucks: all, to: random}
  - {at_s: 6, event: puck_move, pucks: 1, to: {x_m: 3, y_m: 3}}
  - {at_s: 7, event: puck_add, colour: blue, to: {x_m: 4, y_m: 4}}
  - {at_s: 8, event: puck_remove, pucks: 2}
  - {at_s: 9, event: puck_remove, pucks: green}
)");
    ASSERT_EQ(w.events.size(), 9u);
    EXPECT_EQ(w.events[0].kind, EventKind::RobotFail);
    EXPECT_EQ(w.events[0].mode, FailMode::Kill);
    EXPECT_EQ(w.events[0].step, 10);
    EXPECT_EQ(w.events[2].step, 30);
    EXPECT_EQ(w.events[2].placement, Placement::StartLine);
    EXPECT_EQ(w.events[3].mode, FailMode::Stop) << "stop is the default";
    EXPECT_EQ(w.events[4].pucks, PuckSet::All);
    EXPECT_EQ(w.events[5].pucks, PuckSet::One);
    EXPECT_EQ(w.events[5].puck, 1);
    EXPECT_DOUBLE_EQ(w.events[5].pose.x_m, 3.0);
    EXPECT_EQ(w.events[6].colour, Colour::Blue);
    EXPECT_EQ(w.events[7].puck, 2) << "the puck added before it";
    EXPECT_EQ(w.events[8].pucks, PuckSet::Colour);
    EXPECT_EQ(w.events[8].source, "world");
}

TEST(WorldEventsFile, ErrorsNameFileLineAndKey) {
    EXPECT_NE(error_of("  - {at_s: 1, event: robot_explode, robot: r0}\n").find("w.yaml:13:22: events[0].event: unknown event 'robot_explode'"),
              std::string::npos) << error_of("  - {at_s: 1, event: robot_explode, robot: r0}\n");
    EXPECT_NE(error_of("  - {at_s: 1, event: robot_fail, robot: r9}\n").find("events[0].robot: no robot named 'r9'"), std::string::npos);
    EXPECT_NE(error_of("  - {at_s: 100, event: robot_fail, robot: r0}\n").find("events[0].at_s: lies at or past the world's time limit"),
              std::string::npos);
    EXPECT_NE(error_of("  - {at_s: 1, at_step: 3, event: robot_fail, robot: r0}\n").find("as at_s or as at_step"), std::string::npos);
    EXPECT_NE(error_of("  - {at_s: 5, event: robot_fail, robot: r0}\n  - {at_s: 1, event: robot_recover, robot: r0}\n")
                  .find("events[1]: events must be listed in time order"), std::string::npos);
    EXPECT_NE(error_of("  - {at_s: 1, event: puck_add, colour: purple, to: random}\n").find("events[0].colour: must be red, green or blue"),
              std::string::npos);
    EXPECT_NE(error_of("  - {at_s: 1, event: puck_move, pucks: 7, to: random}\n").find("events[0].pucks: no puck 7"), std::string::npos);
    EXPECT_NE(error_of("  - {at_s: 1, event: puck_move, pucks: all, to: {x_m: 2, y_m: 2}}\n").find("several pucks cannot all go to one pose"),
              std::string::npos);
    EXPECT_NE(error_of("  - {at_s: 1, event: robot_join, robot: r1, to: start_line}\n").find("'r1' is in the world already"),
              std::string::npos);
    EXPECT_NE(error_of("  - {at_s: 1, event: puck_add, colour: red, to: {x_m: 20, y_m: 2}}\n").find("lies outside the 10 x 10 m arena"),
              std::string::npos);
    EXPECT_NE(error_of("  - {at_s: 1, event: robot_recover, robot: r0, mode: kill}\n").find("events[0].mode: does not go with robot_recover"),
              std::string::npos);
}

TEST(WorldEvents, AStoppedRobotDropsItsPuckAndIgnoresCommandsUntilItRecovers) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    test::add_puck(w, 5.21, 5, Colour::Red);
    w.events = {{.step = 5, .kind = EventKind::RobotFail, .robot = "r0"}, {.step = 20, .kind = EventKind::RobotRecover, .robot = "r0"}};
    Trial t(w, 1);
    t.start();
    for (int k = 0; k < 5; ++k) {
        t.set_command(0, {0.0, 0.0, k == 0 ? GripperAction::Close : GripperAction::None}, "grasp");
        t.step();
    }
    ASSERT_EQ(t.sim().puck_status(0), PuckStatus::InArena) << "dropped at the failure";
    EXPECT_EQ(t.sim().held_puck(0), -1);
    EXPECT_EQ(t.behaviour(0), "failed");
    ASSERT_EQ(t.events_applied().size(), 1u);
    EXPECT_TRUE(t.events_applied()[0].applied);
    EXPECT_EQ(t.events_applied()[0].pucks, std::vector<int>{0});
    const double x = t.sim().robot_pose(0).x_m;
    for (int k = 0; k < 10; ++k) {
        t.set_command(0, {0.3, 0.0, GripperAction::None}, "walk");
        t.step();
    }
    EXPECT_DOUBLE_EQ(t.sim().robot_pose(0).x_m, x) << "motors off";
    run_to(t, 20);
    t.set_command(0, {0.3, 0.0, GripperAction::None}, "walk");
    t.step();
    EXPECT_GT(t.sim().robot_pose(0).x_m, x + 0.02) << "recovered";
    EXPECT_EQ(t.stats().robots()[0].behaviours.at("failed").steps, 15);
}

TEST(WorldEvents, AJoiningRobotTakesAFreePlaceOnTheStartLine) {
    WorldDef w = load_world_text(kWorld, "w.yaml");
    w.events = {{.step = 3, .kind = EventKind::RobotJoin, .robot = "r2", .placement = Placement::StartLine},
                {.step = 3, .kind = EventKind::RobotJoin, .robot = "r3", .placement = Placement::StartLine}};
    Trial t(w, 1);
    run_to(t, 3);
    ASSERT_EQ(t.sim().robot_count(), 4);
    EXPECT_EQ(t.world().robots[2].name, "r2");
    for (int i : {2, 3}) {
        EXPECT_DOUBLE_EQ(t.sim().robot_pose(i).x_m, 8.0);
        EXPECT_NEAR(std::abs(t.sim().robot_pose(i).yaw_rad), kPi, 1e-6) << "facing the pucks, as the start line does";
        for (int j = 0; j < i; ++j)
            EXPECT_GE((t.sim().robot_pose(i).position() - t.sim().robot_pose(j).position()).norm(), 0.3) << i << " and " << j;
    }
    EXPECT_EQ(t.events_applied_now().size(), 2u);
    t.set_command(2, {}, "walk");
    t.step();
    EXPECT_EQ(t.stats().robots().size(), 4u);
}

TEST(WorldEvents, RandomPlacesKeepPucksOutOfHomeAndWithinAGrippersReach) {
    WorldDef w = load_world_text(kWorld, "w.yaml");
    for (int k = 0; k < 30; ++k) w.events.push_back({.step = 1 + k, .kind = EventKind::PuckMove, .pucks = PuckSet::All, .placement = Placement::Random});
    Trial t(w, 7);
    run_to(t, 31);
    const double margin = 2 * 0.15 + 0.12;
    for (const AppliedEvent& a : t.events_applied()) ASSERT_TRUE(a.applied) << a.outcome;
    for (int p = 0; p < 2; ++p) {
        const Pose2 at = t.sim().puck_pose(p);
        EXPECT_GT(at.x_m, 1.0) << "outside home";
        EXPECT_GE(std::min({at.x_m, at.y_m, 10 - at.x_m, 10 - at.y_m}), margin - 1e-9);
    }
    Trial again(w, 7), other(w, 8);
    run_to(again, 31);
    run_to(other, 31);
    EXPECT_EQ(again.sim().state_hash(), t.sim().state_hash()) << "the same seed, the same places";
    EXPECT_NE(other.sim().state_hash(), t.sim().state_hash());
}

TEST(WorldEvents, AddingAndRemovingPucksChangesTheTotalsAndCanCompleteTheTask) {
    WorldDef w = load_world_text(kWorld, "w.yaml");
    w.events = {{.step = 2, .kind = EventKind::PuckAdd, .colour = Colour::Blue, .placement = Placement::Pose, .pose = {4, 4, 0}},
                {.step = 4, .kind = EventKind::PuckRemove, .pucks = PuckSet::All}};
    Trial t(w, 1);
    run_to(t, 2);
    EXPECT_EQ(t.sim().puck_count(), 3);
    EXPECT_EQ(t.sim().metric().total(Colour::Blue), 1);
    EXPECT_EQ(t.sim().puck_status(2), PuckStatus::InArena);
    run_to(t, 4);
    t.step();
    EXPECT_EQ(t.sim().metric().total(Colour::Red) + t.sim().metric().total(Colour::Green) + t.sim().metric().total(Colour::Blue), 0);
    EXPECT_EQ(t.sim().puck_status(0), PuckStatus::Removed);
    EXPECT_EQ(t.end_reason(), TrialEnd::AllPucksHome) << "nothing left to forage";
}

TEST(WorldEvents, AnEventThatCannotApplyIsRecordedWithItsReason) {
    WorldDef w = load_world_text(kWorld, "w.yaml");
    Trial t(w, 1);
    t.start();
    t.schedule({.step = 0, .kind = EventKind::RobotRecover, .robot = "r0", .source = "supervisor"});  // to the next step
    t.step();
    ASSERT_EQ(t.events_applied().size(), 1u);
    EXPECT_EQ(t.events_applied()[0].step, 1);
    EXPECT_FALSE(t.events_applied()[0].applied);
    EXPECT_EQ(t.events_applied()[0].outcome, "r0 has not failed");
    EXPECT_EQ(t.events_applied()[0].event.source, "supervisor");
}

// A time too large for a step number rounded to the lowest int64 and passed the limit check.
TEST(WorldEventsFile, ATimeFarPastTheLimitIsRefusedNotWrappedToANegativeStep) {
    for (const std::string t : {"1e300", "1e18", "9.3e17"}) {
        const std::string events = "  - {at_s: " + t + ", event: robot_fail, robot: r0}\n";
        EXPECT_NE(error_of(events).find("events[0].at_s: lies at or past the world's time limit"), std::string::npos) << t << ": " << error_of(events);
    }
    EXPECT_NE(error_of("  - {at_step: 9223372036854775807, event: robot_fail, robot: r0}\n").find("at or past the world's time limit"),
              std::string::npos);
    EXPECT_EQ(with_events("  - {at_s: 99.9, event: robot_fail, robot: r0}\n").events[0].step, 999);
}

TEST(WorldEventsFile, AnEventKeyGivenAsNullIsAnError) {
    EXPECT_NE(error_of("  - {at_s: ~, event: robot_fail, robot: r0}\n").find("events[0].at_s: has no value (null)"), std::string::npos)
        << error_of("  - {at_s: ~, event: robot_fail, robot: r0}\n");
    EXPECT_NE(error_of("  - {at_s: 1, event: robot_fail, robot: r0, mode: ~}\n").find("events[0].mode: has no value (null)"), std::string::npos);
    EXPECT_NE(error_of("  - {at_s: 1, event: robot_fail, robot: ~}\n").find("events[0].robot: has no value (null)"), std::string::npos);
}
