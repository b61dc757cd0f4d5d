#include "metric.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace troupe;
using C = Colour;

namespace {
void deposit(SequentialUtility& m, std::vector<Colour> colours) { m.record_step(colours); }
}  // namespace

TEST(SequentialUtility, PerfectOrderScoresHundred) {
    SequentialUtility m({2, 2, 2});
    for (C c : {C::Red, C::Red, C::Green, C::Green, C::Blue, C::Blue}) deposit(m, {c});
    // greens: 1 + 1; blues: 1*1 + 1*1
    EXPECT_DOUBLE_EQ(m.util(), 4.0);
    EXPECT_DOUBLE_EQ(m.util_final(), 100.0);
    EXPECT_TRUE(m.all_home());
}

TEST(SequentialUtility, ReverseOrderScoresZero) {
    SequentialUtility m({2, 2, 2});
    for (C c : {C::Blue, C::Blue, C::Green, C::Green, C::Red, C::Red}) deposit(m, {c});
    EXPECT_DOUBLE_EQ(m.util_final(), 0.0);
}

TEST(SequentialUtility, HandComputedMixedSequence) {
    SequentialUtility m({2, 2, 2});
    deposit(m, {C::Red});    // PropRed 0.5
    deposit(m, {C::Green});  // +0.5
    deposit(m, {C::Blue});   // +0.5*0.5 = 0.25
    deposit(m, {C::Red});    // PropRed 1
    deposit(m, {C::Blue});   // +1*0.5
    deposit(m, {C::Green});  // +1
    EXPECT_DOUBLE_EQ(m.util(), 0.5 + 0.25 + 0.5 + 1.0);
    EXPECT_DOUBLE_EQ(m.util_final(), 100.0 * 2.25 / 4);
}

TEST(SequentialUtility, DepositsInOneStepSeeTheProportionsOfThePreviousStep) {
    SequentialUtility m({1, 1, 1});
    std::vector<double> gains(3);
    const std::vector<Colour> step{C::Red, C::Green, C::Blue};
    m.record_step(step, gains);
    EXPECT_DOUBLE_EQ(gains[0], 0.0);
    EXPECT_DOUBLE_EQ(gains[1], 0.0);  // PropRed was 0 at the end of the previous step
    EXPECT_DOUBLE_EQ(gains[2], 0.0);
    EXPECT_DOUBLE_EQ(m.util_final(), 0.0);
    EXPECT_EQ(m.home(C::Blue), 1);
}

TEST(SequentialUtility, AColourWithNoPucksCountsAsComplete) {
    SequentialUtility m({0, 2, 1});
    deposit(m, {C::Green});  // PropRed = 1 (no reds)
    deposit(m, {C::Blue});   // 1 * 0.5
    EXPECT_DOUBLE_EQ(m.util(), 1.5);
    deposit(m, {C::Green});
    EXPECT_DOUBLE_EQ(m.util_final(), 100.0 * 2.5 / 3);
}

TEST(SequentialUtility, NoGreenOrBlueAtAllIsVacuouslyPerfect) {
    SequentialUtility m({3, 0, 0});
    EXPECT_DOUBLE_EQ(m.util_final(), 100.0);
}
