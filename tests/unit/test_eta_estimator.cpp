// The experiment's ETA (tools/runner/eta_estimator.hpp): its model piece by
// piece, and a whole experiment with a long tail played on a simulated clock,
// whose estimates are compared with the time the schedule really had left.
#include "eta_estimator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using troupe::run::EtaEstimate;
using troupe::run::EtaEstimator;
using troupe::run::TrialWork;

TEST(EtaEstimator, NoEstimateBeforeAnythingIsKnown) {
    const EtaEstimator eta(2);
    const EtaEstimate e = eta.estimate({}, {{"a", "wa", "", 1000, 0, 0}});
    EXPECT_LT(e.remaining_wall_s, 0);
    EXPECT_LT(e.fraction_done(), 0);
}

TEST(EtaEstimator, LengthIsTheMeanOfTheGroupsTrialsLongerThanWhatItHasRun) {
    EtaEstimator eta(1);
    eta.add_finished("a", "wa", "", 100, 1, true);
    eta.add_finished("a", "wa", "", 300, 3, true);
    eta.add_finished("b", "wb", "", 5000, 50, true);
    EXPECT_DOUBLE_EQ(*eta.expected_length_s({"a", "wa", "", 0, 0, 1}), 200);
    EXPECT_DOUBLE_EQ(*eta.expected_length_s({"a", "wa", "", 0, 150, 1}), 300);  // outran the 100 s one
    // Outran its group: every finished trial longer than it, then twice what it has run.
    EXPECT_DOUBLE_EQ(*eta.expected_length_s({"a", "wa", "", 0, 400, 1}), 5000);
    EXPECT_DOUBLE_EQ(*eta.expected_length_s({"a", "wa", "", 0, 6000, 1}), 12000);
    EXPECT_DOUBLE_EQ(*eta.expected_length_s({"a", "wa", "", 7000, 6000, 1}), 7000);  // never past its limit
    // A group not seen yet: its world's trials, else all finished trials.
    EXPECT_DOUBLE_EQ(*eta.expected_length_s({"a2", "wb", "", 0, 0, 1}), 5000);
    EXPECT_NEAR(*eta.expected_length_s({"c", "wc", "", 0, 0, 1}), 5400.0 / 3, 1e-9);
}

// A cell not seen yet: its kind's lengths in other worlds, scaled by how its
// world compares with theirs in the kinds both have run.
TEST(EtaEstimator, ACellNotSeenYetTakesItsKindScaledToItsWorld) {
    EtaEstimator eta(1);
    eta.add_finished("env1/standard", "env1", "/standard", 100, 1, true);
    eta.add_finished("env1/timer", "env1", "/timer", 200, 1, true);
    eta.add_finished("env1/probabilistic", "env1", "/probabilistic", 1000, 1, true);
    eta.add_finished("env4/standard", "env4", "/standard", 300, 1, true);  // 3 x env1's
    eta.add_finished("env4/timer", "env4", "/timer", 200, 1, true);        // 1 x
    EXPECT_DOUBLE_EQ(*eta.expected_length_s({"env4/probabilistic", "env4", "/probabilistic", 0, 0, 1}), 2000);
    // Past the scaled lengths: twice what it has run.
    EXPECT_DOUBLE_EQ(*eta.expected_length_s({"env4/probabilistic", "env4", "/probabilistic", 0, 2500, 1}), 5000);
    // Waiting, alike.
    const EtaEstimate e = eta.estimate({}, {{"env4/probabilistic", "env4", "/probabilistic", 0, 0, 0}});
    EXPECT_DOUBLE_EQ(e.work_left_s, 2000);
    // No kind in common with any other world: its world's trials.
    EXPECT_DOUBLE_EQ(*eta.expected_length_s({"env9/x", "env4", "/x", 0, 0, 1}), 250);
}

TEST(EtaEstimator, ATrialRunBeforeIsAsLongAsItWasThen) {
    EtaEstimator eta(1);
    eta.add_finished("a", "wa", "", 100, 10, true);
    TrialWork known{"a", "wa", "", 0, 0, 0, 2000};
    EXPECT_DOUBLE_EQ(*eta.expected_length_s(known), 2000);
    EXPECT_DOUBLE_EQ(eta.estimate({}, {known}).remaining_wall_s, 200);
    // Past it (it cannot be the same trial): the model again.
    known.sim_done_s = 2500;
    known.wall_elapsed_s = 1;
    EXPECT_DOUBLE_EQ(*eta.expected_length_s(known), 5000);
}

TEST(EtaEstimator, FailedTrialsCountAsWorkButNotAsLengths) {
    EtaEstimator eta(1);
    eta.add_finished("a", "wa", "", 100, 1, true);
    eta.add_finished("a", "wa", "", 7, 1, false);
    EXPECT_DOUBLE_EQ(*eta.expected_length_s({"a", "wa", "", 0, 0, 1}), 100);
    EXPECT_DOUBLE_EQ(eta.estimate({}, {}).work_done_s, 107);
}

TEST(EtaEstimator, EarlierRunsGiveLengthsAndSpeeds) {
    EtaEstimator eta(1);
    eta.add_earlier("long", "wlong", "", 4000, 40);
    const EtaEstimate e = eta.estimate({}, {{"long", "wlong", "", 0, 0, 0}, {"long", "wlong", "", 0, 0, 0}});
    EXPECT_DOUBLE_EQ(e.remaining_wall_s, 80);
    // Work done counts this run's only.
    EXPECT_DOUBLE_EQ(e.work_done_s, 0);
    EXPECT_DOUBLE_EQ(e.fraction_done(), 0);
}

TEST(EtaEstimator, SpeedIsTheGroupsElseEveryones) {
    EtaEstimator eta(1);
    eta.add_finished("fast", "wfast", "", 1000, 10, true);  // 100 sim s per s
    eta.add_earlier("slow", "wslow", "", 1000, 100);         // 10
    EXPECT_DOUBLE_EQ(*eta.speed({"fast", "wfast", "", 0, 0, 0}, {}), 100);
    EXPECT_DOUBLE_EQ(*eta.speed({"slow", "wslow", "", 0, 0, 0}, {}), 10);
    EXPECT_DOUBLE_EQ(*eta.speed({"new", "wnew", "", 0, 0, 0}, {}), 100);
    // A running trial of its group counts with this run's.
    EXPECT_DOUBLE_EQ(*eta.speed({"slow", "wslow", "", 0, 0, 0}, {{"slow", "wslow", "", 0, 200, 10}}), 20);
}

// The case: four long trials side by side at the end of an
// experiment. The time left is the longest's, and is not near zero.
TEST(EtaEstimator, ATailOfLongTrialsSideBySideCountsTheLongest) {
    EtaEstimator eta(4);
    for (int i = 0; i < 20; ++i) eta.add_finished("short", "wshort", "", 100, 1, true);  // 100 sim s per s
    eta.add_earlier("long", "wlong", "", 12000, 120);
    const std::vector<TrialWork> running{{"long", "wlong", "", 0, 6000, 60}, {"long", "wlong", "", 0, 3000, 30}, {"long", "wlong", "", 0, 9000, 90}, {"long", "wlong", "", 0, 1200, 12}};
    const EtaEstimate e = eta.estimate(running, {});
    EXPECT_DOUBLE_EQ(e.remaining_wall_s, (12000.0 - 1200) / 100);
    EXPECT_DOUBLE_EQ(e.work_left_s, 4 * 12000.0 - 6000 - 3000 - 9000 - 1200);
}

TEST(EtaEstimator, WaitingTrialsTakeTheSlotThatFreesFirst) {
    EtaEstimator eta(2);
    eta.add_earlier("a", "wa", "", 100, 10);  // 10 s a trial
    // Slot 1 frees in 5 s, slot 2 in 8 s: three waiting trials end at 15, 18, 25.
    const EtaEstimate e = eta.estimate({{"a", "wa", "", 0, 50, 5}, {"a", "wa", "", 0, 20, 2}}, {{"a", "wa", "", 0, 0, 0}, {"a", "wa", "", 0, 0, 0}, {"a", "wa", "", 0, 0, 0}});
    EXPECT_DOUBLE_EQ(e.remaining_wall_s, 25);
}

namespace {

struct Synthetic {
    std::string group, world, kind;
    double length_s;  // simulated
    double speed;     // simulated s per wall s in its slot
    double area_per_robot_m2 = 0;  // told to the estimator before the run (0: not)
};

struct Checkpoint {
    double at_s, estimate_s, trial_count_estimate_s;
};

// Plays the schedule with `slots` trials side by side on a simulated wall
// clock ticking tick_s, asking the estimator (and the old count of trials) at
// every tick; returns the checkpoints and the schedule's real end.
std::vector<Checkpoint> play(const std::vector<Synthetic>& trials, int slots, double tick_s, double& end_s) {
    EtaEstimator eta(slots);
    for (const Synthetic& t : trials) eta.set_area_per_robot(t.group, t.area_per_robot_m2);
    struct Slot {
        std::size_t trial;
        double done_s, started_s;
    };
    std::vector<Slot> running;
    std::size_t next = 0, finished = 0;
    double now = 0;
    std::vector<Checkpoint> out;
    while (finished < trials.size()) {
        while (static_cast<int>(running.size()) < slots && next < trials.size()) running.push_back({next++, 0, now});
        std::vector<TrialWork> in_slots, waiting;
        for (const Slot& s : running) in_slots.push_back({trials[s.trial].group, trials[s.trial].world, trials[s.trial].kind, 43200, s.done_s, now - s.started_s});
        for (std::size_t i = next; i < trials.size(); ++i) waiting.push_back({trials[i].group, trials[i].world, trials[i].kind, 43200, 0, 0});
        const double by_count = finished > 0 ? now / static_cast<double>(finished) * static_cast<double>(trials.size() - finished) : -1;
        out.push_back({now, eta.estimate(in_slots, waiting).remaining_wall_s, by_count});
        now += tick_s;
        for (std::size_t i = 0; i < running.size();) {
            Slot& s = running[i];
            s.done_s += trials[s.trial].speed * tick_s;
            if (s.done_s + 1e-9 >= trials[s.trial].length_s) {
                eta.add_finished(trials[s.trial].group, trials[s.trial].world, trials[s.trial].kind, trials[s.trial].length_s, now - s.started_s, true);
                ++finished;
                running.erase(running.begin() + static_cast<long>(i));
            } else {
                ++i;
            }
        }
    }
    end_s = now;
    return out;
}

const Checkpoint& at_fraction(const std::vector<Checkpoint>& points, double end_s, double fraction) {
    return *std::min_element(points.begin(), points.end(), [&](const Checkpoint& a, const Checkpoint& b) {
        return std::abs(a.at_s - fraction * end_s) < std::abs(b.at_s - fraction * end_s);
    });
}

// Like the study's experiment (docs/RESULTS.md): four worlds x three
// algorithms x five trials, cell by cell, two slots; one algorithm six to ten
// times as long as the others in every world, the last world's trials two to
// three times the others' and slower to simulate, so the last cell, not seen
// before it starts, is nearly half of all the work.
std::vector<Synthetic> long_tail_experiment() {
    std::vector<Synthetic> trials;
    const double world_length_s[4] = {700, 650, 600, 1700};
    const double speed[4] = {600, 500, 450, 300};
    const double algorithm_factor[3] = {1.0, 1.2, 8.0};
    for (int world = 0; world < 4; ++world)
        for (int algorithm = 0; algorithm < 3; ++algorithm)
            for (int trial = 0; trial < 5; ++trial) {
                // Lengths spread -30 % .. +30 % within a cell, in no order; the last cell longer still.
                const double spread = 0.7 + 0.6 * ((trial * 3 + world + algorithm) % 5) / 4.0;
                const double tail = world == 3 && algorithm == 2 ? 1.5 : 1.0;
                const std::string w = "env" + std::to_string(world + 1), a = std::to_string(algorithm);
                trials.push_back({w + "|" + a, w, a, world_length_s[world] * algorithm_factor[algorithm] * spread * tail, speed[world]});
            }
    return trials;
}

// The study's experiment on a first run: docs/RESULTS.md's mean finish times, each cell's five
// spread -30 % .. +30 %, all at one speed; env4's arena is four times env1-3's. with_areas:
// whether the estimator is told each world's arena per robot.
std::vector<Synthetic> first_run_of_the_study(bool with_areas) {
    const double finish_s[4][3] = {{655, 860, 5035}, {640, 860, 2905}, {554, 835, 6582}, {1767, 1585, 20381}};
    std::vector<Synthetic> trials;
    for (int world = 0; world < 4; ++world)
        for (int algorithm = 0; algorithm < 3; ++algorithm)
            for (int trial = 0; trial < 5; ++trial) {
                const double spread = 0.7 + 0.6 * ((trial * 3 + world + algorithm) % 5) / 4.0;
                const std::string w = "env" + std::to_string(world + 1), a = "|" + std::to_string(algorithm);
                const double area = (world == 3 ? 17.5 * 17.5 : 8.75 * 8.75) / 4;
                trials.push_back({w + a, w, a, finish_s[world][algorithm] * spread, 800, with_areas ? area : 0});
            }
    return trials;
}

}  // namespace

TEST(EtaEstimator, OnAFirstRunOfTheStudyTheArenaEachRobotSearchesKeepsTheEtaWithinAFactorOfTwo) {
    for (const bool with_areas : {true, false}) {
        double end_s = 0;
        const std::vector<Checkpoint> points = play(first_run_of_the_study(with_areas), 2, 0.05, end_s);
        for (double fraction : {0.25, 0.5, 0.75}) {
            const Checkpoint& c = at_fraction(points, end_s, fraction);
            const double ratio = c.estimate_s / (end_s - c.at_s);
            SCOPED_TRACE(std::string(with_areas ? "with" : "without") + " areas, at " + std::to_string(fraction) + " of the run: " +
                         std::to_string(ratio) + " of the time left");
            if (with_areas) {
                EXPECT_GE(ratio, 0.5);
                EXPECT_LE(ratio, 2.0);
            } else if (fraction == 0.25) {
                // Before env4's first trials end nothing else tells that its trials are long.
                EXPECT_LT(ratio, 0.5) << "the test tells the two apart";
            }
        }
    }
}

TEST(EtaEstimator, ALongTailExperimentsEtaIsWithinAFactorOfTwoAtHalfWay) {
    double end_s = 0;
    const std::vector<Checkpoint> points = play(long_tail_experiment(), 2, 0.05, end_s);
    ASSERT_GT(end_s, 0);
    for (double fraction : {0.5, 0.75}) {
        const Checkpoint& c = at_fraction(points, end_s, fraction);
        const double actual_s = end_s - c.at_s;
        SCOPED_TRACE("at " + std::to_string(fraction) + " of the run: estimate " + std::to_string(c.estimate_s) + " s, actual " +
                     std::to_string(actual_s) + " s, by trial count " + std::to_string(c.trial_count_estimate_s) + " s");
        ASSERT_GT(c.estimate_s, 0);
        EXPECT_GE(c.estimate_s, actual_s / 2);
        EXPECT_LE(c.estimate_s, actual_s * 2);
    }
    // The count of trials, the estimate before, is far off on this schedule at half-way:
    // the test tells the two apart.
    const Checkpoint& half = at_fraction(points, end_s, 0.5);
    EXPECT_LT(half.trial_count_estimate_s, (end_s - half.at_s) / 2);
}

// The case exactly: the short trials done, four long ones left in four
// slots. After the first pass the earlier run's lengths are known: within 10 %.
TEST(EtaEstimator, AResumedExperimentKnowsItsLongTrials) {
    std::vector<Synthetic> trials;
    for (int i = 0; i < 16; ++i) trials.push_back({"short", "wshort", "", 300.0 + 40 * (i % 4), 500});
    for (int i = 0; i < 4; ++i) trials.push_back({"long", "wlong", "", 30000.0 + 2000 * i, 250});
    double end_s = 0;
    const std::vector<Checkpoint> points = play(trials, 4, 0.05, end_s);
    const Checkpoint& half = at_fraction(points, end_s, 0.5);
    EXPECT_GE(half.estimate_s, (end_s - half.at_s) / 2);
    EXPECT_LE(half.estimate_s, (end_s - half.at_s) * 2);

    // The same long trials again, their lengths known from the run before.
    EtaEstimator eta(4);
    for (int i = 0; i < 4; ++i) eta.add_earlier("long", "wlong", "", 30000.0 + 2000 * i, (30000.0 + 2000 * i) / 250);
    std::vector<TrialWork> running;
    for (int i = 0; i < 4; ++i) running.push_back({"long", "wlong", "", 43200, 250.0 * 10, 10});
    const double actual_s = (36000.0 - 2500) / 250;
    EXPECT_NEAR(eta.estimate(running, {}).remaining_wall_s, actual_s, 0.1 * actual_s);
}

// A world none of whose trials has ended: its cells are the same kinds' in the other worlds,
// scaled by the arena each robot searches (here four times as much), until one of its own ends.
TEST(EtaEstimator, AWorldNotSeenYetIsScaledByTheAreaEachRobotSearches) {
    EtaEstimator eta(1);
    eta.set_area_per_robot("small|a", 19.1);
    eta.set_area_per_robot("big|a", 76.6);
    eta.add_finished("small|a", "small", "|a", 1000, 10, true);
    EXPECT_NEAR(eta.estimate({}, {{"big|a", "big", "|a", 43200, 0, 0}}).work_left_s, 1000 * 76.6 / 19.1, 1e-6);
    // Without the areas, nothing tells the worlds apart: the other world's length as it is.
    EtaEstimator blind(1);
    blind.add_finished("small|a", "small", "|a", 1000, 10, true);
    EXPECT_DOUBLE_EQ(blind.estimate({}, {{"big|a", "big", "|a", 43200, 0, 0}}).work_left_s, 1000);
    // Once a kind has run in both worlds, their measured ratio rules.
    eta.set_area_per_robot("small|b", 19.1);
    eta.set_area_per_robot("big|b", 76.6);
    eta.add_finished("small|b", "small", "|b", 500, 5, true);
    eta.add_finished("big|b", "big", "|b", 1000, 10, true);
    EXPECT_DOUBLE_EQ(eta.estimate({}, {{"big|a", "big", "|a", 43200, 0, 0}}).work_left_s, 2000);
}
