// The trial library: the order in which hooks are called, the step's event
// arrays, and the record that explains a trial (behaviour runs, grasps, drops,
// deposits, the longest interval without a deposit, Util at horizons).
#include "results_writer.hpp"
#include "test_worlds.hpp"
#include "trial.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

using namespace troupe;

namespace {

// One robot inside home facing the left wall, one green puck between its paddles.
WorldDef robot_and_puck_in_home() {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 0.7, 5, kPi);
    test::add_puck(w, 0.49, 5, Colour::Green);
    return w;
}

// Two robots, each with a red puck ahead of it, outside home.
WorldDef two_robots_two_reds() {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 3, 0);
    test::add_puck(w, 5.21, 3, Colour::Red);
    test::add_robot(w, "r1", 5, 7, 0);
    test::add_puck(w, 5.21, 7, Colour::Red);
    return w;
}

// Records every call in order, with the step it saw.
struct Recorder final : TrialHook {
    std::string name;
    std::vector<std::string>* log;
    Recorder(std::string n, std::vector<std::string>* l) : name(std::move(n)), log(l) {}
    void pre_step(Trial& t) override { log->push_back(name + " pre " + std::to_string(t.step_index())); }
    void post_step(Trial&, const StepEvents& e) override { log->push_back(name + " post " + std::to_string(e.step)); }
    void finished(Trial& t) override { log->push_back(name + " finished " + std::to_string(t.step_index())); }
};

void act(Trial& t, int robot, GripperAction a, const std::string& behaviour, int steps = 1) {
    for (int i = 0; i < steps; ++i) {
        t.set_command(robot, {0.0, 0.0, i == 0 ? a : GripperAction::None}, behaviour);
        t.step();
    }
}

}  // namespace

TEST(Trial, HooksRunInTheDocumentedOrderAndFinishedOnce) {
    WorldDef w = test::bare_world();
    w.time_limit_s = 0.2;  // two steps
    test::add_robot(w, "r0", 5, 5, 0);
    Trial t(w, 1);
    std::vector<std::string> log;
    Recorder a("a", &log), b("b", &log);
    t.add_hook(a);
    t.add_hook(b);
    t.start();
    while (!t.finished()) t.step();
    t.end(TrialEnd::Supervisor);  // already over: nothing more
    EXPECT_EQ(log, (std::vector<std::string>{"a pre 0", "b pre 0", "a post 0", "b post 0", "a pre 1", "b pre 1",
                                             "a post 1", "b post 1", "a finished 2", "b finished 2"}));
    EXPECT_EQ(t.end_reason(), TrialEnd::TimeLimit);
    EXPECT_EQ(status_of(t.end_reason()), "truncated");
}

TEST(Trial, APuckIsNamedByItsIndexAndOnlyThatExactNameGivesTheIndexBack) {
    EXPECT_EQ(puck_object_name(3), "puck:3");
    for (int k : {0, 7, 120}) EXPECT_EQ(puck_of_object_name(puck_object_name(k)), k);
    EXPECT_EQ(puck_of_object_name("robot1"), std::nullopt);  // not a puck's name: a robot's
    EXPECT_EQ(puck_of_object_name("pucks:1"), std::nullopt);
    for (const char* bad : {"puck:", "puck:3a", "puck: 3", "puck:-1", "puck:+3", "puck:3.0", "puck:99999999999"})
        EXPECT_EQ(puck_of_object_name(bad), -1) << bad;
}

TEST(Trial, EndingFromOutsideRunsTheFinishedHooks) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    Trial t(w, 1);
    std::vector<std::string> log;
    Recorder a("a", &log);
    t.add_hook(a);
    t.step();
    t.end(TrialEnd::Interrupted);
    t.step();  // over: does nothing
    EXPECT_EQ(t.step_index(), 1);
    EXPECT_EQ(log.back(), "a finished 1");
    EXPECT_EQ(status_of(t.end_reason()), "interrupted");
}

TEST(Trial, StepEventsReportGraspsDropsAndDepositsOfThatStepOnly) {
    Trial t(two_robots_two_reds(), 1);
    struct Events final : TrialHook {
        std::vector<StepEvents> seen;
        void post_step(Trial&, const StepEvents& e) override {
            StepEvents copy;
            copy.step = e.step;
            copy.detaches = e.detaches;
            seen.push_back(copy);
            grasps.push_back(std::vector<GraspEvent>(e.grasps.begin(), e.grasps.end()));
            releases.push_back(std::vector<ReleaseEvent>(e.releases.begin(), e.releases.end()));
        }
        std::vector<std::vector<GraspEvent>> grasps;
        std::vector<std::vector<ReleaseEvent>> releases;
    } events;
    t.add_hook(events);
    t.set_command(0, {0, 0, GripperAction::Close});
    t.set_command(1, {0, 0, GripperAction::Close});
    t.step();
    t.step();
    t.note_detach(1, "gone");
    t.step();  // the paddles (3 steps) close now: both grasp
    t.set_command(0, {0, 0, GripperAction::Open});
    t.step();  // r0 lets go outside home
    ASSERT_EQ(events.grasps.size(), 4u);
    EXPECT_TRUE(events.grasps[0].empty());
    ASSERT_EQ(events.grasps[2].size(), 2u);
    EXPECT_EQ(events.grasps[2][0].robot, 0);
    EXPECT_EQ(events.grasps[2][1].robot, 1);
    EXPECT_EQ(events.grasps[2][1].puck, 1);
    ASSERT_EQ(events.seen[2].detaches.size(), 1u);
    EXPECT_EQ(events.seen[2].detaches[0].reason, "gone");
    EXPECT_TRUE(events.seen[3].detaches.empty());
    ASSERT_EQ(events.releases[3].size(), 1u);
    EXPECT_FALSE(events.releases[3][0].home);
    const RobotTally& r0 = t.stats().robots()[0];
    EXPECT_EQ(r0.grasps, 1);
    EXPECT_EQ(r0.drops_outside_home, 1);
    EXPECT_EQ(r0.deposits, 0);
    EXPECT_EQ(t.stats().robots()[1].detaches, 1);
}

TEST(TrialStats, BehaviourRunsAreCountedAsStepsEpisodesAndTheLongestRun) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    Trial t(w, 1);
    const std::vector<std::string> sequence{"walk", "walk", "avoid", "avoid", "avoid", "walk", "avoid", "", "avoid"};
    for (const std::string& b : sequence) {
        t.set_command(0, {}, b);
        t.step();
    }
    const RobotTally& r = t.stats().robots()[0];
    EXPECT_EQ(r.steps_reported, 8);
    EXPECT_EQ(r.behaviours.at("walk").steps, 3);
    EXPECT_EQ(r.behaviours.at("walk").episodes, 2);
    EXPECT_EQ(r.behaviours.at("walk").longest_steps, 2);
    EXPECT_EQ(r.behaviours.at("avoid").steps, 5);
    EXPECT_EQ(r.behaviours.at("avoid").episodes, 3) << "a step without a report ends a run";
    EXPECT_EQ(r.behaviours.at("avoid").longest_steps, 3);
}

TEST(TrialStats, TheLongestIntervalWithoutADepositRunsToTheEndWhenPucksRemain) {
    // 4 s idle, a deposit during step 43, then nothing until the 300 s limit.
    auto run = [](double stall_flag_s) {
        WorldDef w = robot_and_puck_in_home();
        test::add_puck(w, 5, 5, Colour::Red);  // never fetched
        w.time_limit_s = 300.0;
        TrialOptions options;
        options.stall_flag_s = stall_flag_s;
        auto t = std::make_unique<Trial>(w, 1, options);
        for (int k = 0; k < 40; ++k) t->step();
        act(*t, 0, GripperAction::Close, "grasp", 3);
        act(*t, 0, GripperAction::Open, "drop", 1);
        while (!t->finished()) t->step();
        return t;
    };
    const auto t = run(1800.0);
    ASSERT_EQ(t->sim().deposits().size(), 1u);
    EXPECT_EQ(t->sim().deposits()[0].step, 43);
    EXPECT_EQ(t->stats().longest_without_deposit_from_step(), 43);
    EXPECT_EQ(t->stats().longest_without_deposit_steps(), 3000 - 43);
    EXPECT_FALSE(t->stats().stalled(0.1)) << "296 s is below the 1800 s flag";
    EXPECT_TRUE(run(200.0)->stats().stalled(0.1));
}

TEST(TrialStats, UtilAtAHorizonIsTheFinalValueForATrialDoneBeforeIt) {
    TrialOptions options;
    options.horizons_s = {0.2, 100.0};
    Trial t(robot_and_puck_in_home(), 1, options);
    act(t, 0, GripperAction::Close, "grasp", 3);
    ASSERT_TRUE(t.stats().util_at()[0].util_final.has_value());
    EXPECT_DOUBLE_EQ(*t.stats().util_at()[0].util_final, 0.0) << "nothing home at 0.2 s";
    act(t, 0, GripperAction::Open, "drop", 1);
    ASSERT_TRUE(t.finished());
    EXPECT_EQ(t.end_reason(), TrialEnd::AllPucksHome);
    ASSERT_TRUE(t.stats().util_at()[1].util_final.has_value());
    EXPECT_DOUBLE_EQ(*t.stats().util_at()[1].util_final, 100.0);
    EXPECT_EQ(t.stats().robots()[0].deposits, 1);
    EXPECT_EQ(t.stats().longest_without_deposit_steps(), 3);
}

TEST(TrialStats, AHorizonNotReachedByATruncatedTrialIsEmpty) {
    WorldDef w = robot_and_puck_in_home();
    w.time_limit_s = 1.0;
    TrialOptions options;
    options.horizons_s = {0.5, 2.0};
    Trial t(w, 1, options);
    while (!t.finished()) t.step();
    EXPECT_EQ(t.end_reason(), TrialEnd::TimeLimit);
    EXPECT_TRUE(t.stats().util_at()[0].util_final.has_value());
    EXPECT_FALSE(t.stats().util_at()[1].util_final.has_value());
    EXPECT_FALSE(t.stats().stalled(0.1));
}

// Found by the fuzzers (tests/fuzz/corpus/fuzz_viewer_messages/name-not-utf8): a name that is
// not UTF-8 made the JSON writer throw, so a server would have lost its results at the end.
TEST(Results, NamesThatAreNotUtf8AreWrittenNotThrownOn) {
    WorldDef w = test::bare_world();
    w.name = "w\xff\xfe";
    test::add_robot(w, "r0", 5, 5, 0);
    Trial t(w, 1);
    t.set_command(0, {}, "walk\xc3");
    t.step();
    t.end(TrialEnd::Supervisor);
    std::string text;
    EXPECT_NO_THROW(text = results_json(t, {}));
    EXPECT_NE(text.find("\"status\": \"ended\""), std::string::npos);
}
