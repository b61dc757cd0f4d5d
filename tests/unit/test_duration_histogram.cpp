// The histogram behind troupe-server --round-times and the LCM floor benchmark's
// round figures: exact to a tenth of a microsecond below 102.4 µs, within 0.2 % above.
#include "duration_histogram.hpp"

#include <gtest/gtest.h>

#include <chrono>

using troupe::DurationHistogram;

TEST(DurationHistogram, EmptyGivesZeros) {
    const DurationHistogram h;
    EXPECT_EQ(h.count(), 0u);
    EXPECT_EQ(h.mean_us(), 0.0);
    EXPECT_EQ(h.percentile_us(0.5), 0.0);
}

TEST(DurationHistogram, ShortDurationsAreExactToATenthOfAMicrosecond) {
    DurationHistogram h;
    for (int us = 1; us <= 100; ++us) h.add(us + 0.05);
    EXPECT_EQ(h.count(), 100u);
    EXPECT_DOUBLE_EQ(h.percentile_us(0.0), 1.0);
    EXPECT_DOUBLE_EQ(h.percentile_us(0.5), 50.0);   // the 50th of 100, rank 49
    EXPECT_DOUBLE_EQ(h.percentile_us(0.9), 90.0);
    EXPECT_DOUBLE_EQ(h.percentile_us(1.0), 100.0);
    EXPECT_NEAR(h.mean_us(), 50.55, 1e-9);         // the mean is of the durations themselves
}

TEST(DurationHistogram, LongDurationsKeepTheirPercentilesWithinAFifthOfAPercent) {
    DurationHistogram h;
    for (int k = 0; k < 10000; ++k) h.add(1000.0 + 0.7 * k);  // 1 ms to 8 ms
    for (const double q : {0.1, 0.5, 0.9, 0.99}) {
        const double exact = 1000.0 + 0.7 * static_cast<double>(static_cast<int>(q * 9999));
        EXPECT_LE(h.percentile_us(q), exact) << q;
        EXPECT_GT(h.percentile_us(q), exact * 0.998) << q;
    }
    for (const double seconds : {0.5, 3.0, 60.0}) {
        DurationHistogram one;
        one.add(seconds * 1e6);
        EXPECT_GT(one.percentile_us(0.5), seconds * 1e6 * 0.998) << seconds;
        EXPECT_LE(one.percentile_us(0.5), seconds * 1e6) << seconds;
    }
}

TEST(DurationHistogram, AClockSpanIsCountedInMicroseconds) {
    DurationHistogram h;
    h.add(std::chrono::nanoseconds(42'300));
    h.add(std::chrono::milliseconds(5));
    EXPECT_DOUBLE_EQ(h.percentile_us(0.0), 42.3);
    EXPECT_GT(h.percentile_us(1.0), 5000.0 * 0.998);
    EXPECT_NEAR(h.mean_us(), (42.3 + 5000.0) / 2, 1e-9);
}

TEST(DurationHistogram, NegativeAndHugeDurationsAreCountedAtTheEnds) {
    DurationHistogram h;
    h.add(-5.0);   // a clock that stepped back
    h.add(1e15);   // beyond the last bin (about 430 s)
    EXPECT_EQ(h.count(), 2u);
    EXPECT_EQ(h.percentile_us(0.0), 0.0);
    EXPECT_GT(h.percentile_us(1.0), 4.2e8);
    EXPECT_LE(h.percentile_us(1.0), 4.3e8);
}
