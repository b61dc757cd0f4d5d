// The retransmission timeout of lock-step resends (proto_lcm/retransmit_timer.hpp):
// RFC 6298's estimator, bounded, doubled per copy within a round.
#include "retransmit_timer.hpp"

#include <gtest/gtest.h>

using troupe::RetransmitTimer;
using us = std::chrono::microseconds;
using ms = std::chrono::milliseconds;

TEST(RetransmitTimer, BeforeAnyRoundTripItWaitsTheUpperBound) {
    const RetransmitTimer t(ms(100), us(1000));
    EXPECT_EQ(t.timeout(), ms(100));
    EXPECT_EQ(t.timeout(3), ms(100)) << "never past the upper bound";
}

TEST(RetransmitTimer, TheFirstRoundTripSetsTheMeanAndHalfItAsTheDeviation) {
    RetransmitTimer t(ms(100), us(1000));
    t.sample(us(4000));
    EXPECT_DOUBLE_EQ(t.smoothed_us(), 4000.0);
    EXPECT_DOUBLE_EQ(t.deviation_us(), 2000.0);
    EXPECT_EQ(t.timeout(), us(4000 + 4 * 2000));
}

TEST(RetransmitTimer, LaterRoundTripsMoveTheMeanByAnEighthAndTheDeviationByAQuarter) {
    RetransmitTimer t(ms(100), us(10));
    t.sample(us(400));
    t.sample(us(800));
    // RTTVAR = 3/4 * 200 + 1/4 * |400 - 800| = 250, then SRTT = 7/8 * 400 + 1/8 * 800 = 450.
    EXPECT_DOUBLE_EQ(t.deviation_us(), 250.0);
    EXPECT_DOUBLE_EQ(t.smoothed_us(), 450.0);
    EXPECT_EQ(t.timeout(), us(450 + 1000));
}

TEST(RetransmitTimer, ASteadyRoundTripKeepsAtLeastTheLowerBoundAsMargin) {
    RetransmitTimer t(ms(100), us(1000));
    for (int k = 0; k < 200; ++k) t.sample(us(300));
    EXPECT_NEAR(t.smoothed_us(), 300.0, 1e-6);
    EXPECT_LT(t.deviation_us(), 1.0);
    EXPECT_EQ(t.timeout(), us(1300)) << "SRTT + the lower bound, however steady";
}

TEST(RetransmitTimer, EachCopyDoublesTheWaitUpToTheUpperBound) {
    RetransmitTimer t(ms(10), us(1000));
    for (int k = 0; k < 200; ++k) t.sample(us(500));
    EXPECT_EQ(t.timeout(0), us(1500));
    EXPECT_EQ(t.timeout(1), us(3000));
    EXPECT_EQ(t.timeout(2), us(6000));
    EXPECT_EQ(t.timeout(3), ms(10));
    EXPECT_EQ(t.timeout(40), ms(10));
}

TEST(RetransmitTimer, AJitteryRoundTripWaitsLongerThanASteadyOneOfTheSameMean) {
    RetransmitTimer steady(ms(100), us(100)), jittery(ms(100), us(100));
    for (int k = 0; k < 100; ++k) {
        steady.sample(us(2000));
        jittery.sample(us(k % 2 ? 500 : 3500));
    }
    EXPECT_GT(jittery.timeout(), steady.timeout() + us(3000));
}

TEST(RetransmitTimer, ALongRoundTripIsCutToTheUpperBoundAndBoundsGivenSwappedAreTakenInOrder) {
    RetransmitTimer t(us(500), ms(50));  // lower and upper given the wrong way round
    EXPECT_EQ(t.highest(), ms(50));
    EXPECT_EQ(t.lowest(), us(500));
    t.sample(ms(200));
    EXPECT_EQ(t.timeout(), ms(50));
    t.sample(us(-5));  // a clock that went back counts as no time at all
    EXPECT_GE(t.smoothed_us(), 0.0);
}

TEST(RetransmitTimer, ALongSteadyRoundTripWaitsAtLeastTwiceItsLength) {
    RetransmitTimer t(ms(1000), us(1000));
    for (int k = 0; k < 200; ++k) t.sample(ms(30));
    EXPECT_EQ(t.timeout(), ms(60)) << "2 SRTT, more than SRTT + the lower bound";
    EXPECT_EQ(t.timeout(1), ms(120));
}

TEST(RetransmitTimer, ARoundThatNeededCopiesBacksTheNextOffByTwoDoublingsAtMostUntilOneNeedsNone) {
    RetransmitTimer t(ms(100), us(1000));
    for (int k = 0; k < 200; ++k) t.round_done(us(500), 0);
    const auto rto = t.timeout();
    EXPECT_EQ(rto, us(1500));
    const auto samples = t.samples();
    t.round_done(us(2000), 1);
    EXPECT_EQ(t.samples(), samples) << "Karn: no sample from a round with copies";
    EXPECT_EQ(t.timeout(), 2 * rto);
    t.round_done(us(9000), 3);
    EXPECT_EQ(t.timeout(), 4 * rto) << "two doublings at most";
    EXPECT_EQ(t.timeout(1), 8 * rto);
    t.round_done(us(500), 0);
    EXPECT_EQ(t.backoff(), 0);
    EXPECT_EQ(t.timeout(), rto);
}

TEST(RetransmitTimer, ARobotThatBecameSlowerForGoodIsMeasuredAfterEightRoundsThatNeededCopies) {
    RetransmitTimer t(ms(100), us(250));
    for (int k = 0; k < 200; ++k) t.round_done(us(300), 0);
    const auto before = t.timeout();
    // From now on every answer takes 20 ms: each round's first wait is too short, so each needs copies.
    int rounds = 0;
    while (t.timeout() <= ms(20) && rounds < 200) {
        t.round_done(ms(20), 4);
        ++rounds;
    }
    EXPECT_GT(t.timeout(), ms(20)) << "the slower answers were learnt";
    EXPECT_LE(rounds, 8 * 12) << "within a few runs of eight rounds";
    EXPECT_GT(t.timeout(), before);
}
