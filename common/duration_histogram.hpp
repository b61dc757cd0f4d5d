// Durations counted into bins of fixed relative width, so that a trial of any
// length keeps its percentiles in at most 100 kB a histogram (the bins up to the
// longest duration added: 40 kB for rounds up to 10 ms): troupe-server's
// --round-times (where a lock-step round's time goes) and the LCM floor
// benchmark's own rounds, read side by side in docs/PERFORMANCE.md.
//
// A duration is kept in tenths of a microsecond. Below 102.4 µs each tenth has
// its own bin; above, a bin is 1/512 of its value wide (0.2 %), up to about
// 7 minutes; longer durations share the last bin, and a negative one (or NaN)
// counts as 0. A percentile is the lower edge of the bin it falls in.
#pragma once

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <vector>

namespace troupe {

class DurationHistogram {
public:
    void add(double microseconds) {
        const double us = std::max(0.0, microseconds);  // NaN too: max(0, NaN) is 0
        const double tenths = us * 10.0;
        const std::uint64_t x = tenths >= static_cast<double>(kMaxTenths) ? kMaxTenths : static_cast<std::uint64_t>(tenths);
        const std::size_t b = bin_of(x);
        if (bins_.size() <= b) bins_.resize(b + 1, 0);
        ++bins_[b];
        ++count_;
        sum_us_ += us;
    }

    // The span from one reading of the clock to a later one.
    template <class Rep, class Period>
    void add(std::chrono::duration<Rep, Period> span) {
        add(std::chrono::duration<double, std::micro>(span).count());
    }

    std::uint64_t count() const { return count_; }
    double mean_us() const { return count_ ? sum_us_ / static_cast<double>(count_) : 0.0; }

    // The duration below which a fraction q (0..1) of those added lie; 0 when none were.
    double percentile_us(double q) const {
        if (count_ == 0) return 0.0;
        const auto rank = static_cast<std::uint64_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_ - 1));
        std::uint64_t seen = 0;
        for (std::size_t b = 0; b < bins_.size(); ++b) {
            seen += bins_[b];
            if (seen > rank) return static_cast<double>(lower_edge(b)) / 10.0;
        }
        return static_cast<double>(lower_edge(bins_.size() - 1)) / 10.0;
    }

private:
    static constexpr std::uint64_t kSub = 512;                    // bins per doubling above 2 * kSub tenths
    static constexpr std::uint64_t kMaxTenths = std::uint64_t{1} << 32;  // about 430 s

    static std::size_t bin_of(std::uint64_t x) {
        if (x < 2 * kSub) return static_cast<std::size_t>(x);
        const auto shift = static_cast<std::uint64_t>(std::bit_width(x)) - 10;  // x >> shift is in [kSub, 2 kSub)
        return static_cast<std::size_t>(kSub * shift + (x >> shift));
    }
    static std::uint64_t lower_edge(std::size_t b) {
        if (b < 2 * kSub) return b;
        const std::uint64_t shift = b / kSub - 1;
        return (b - kSub * shift) << shift;
    }

    std::vector<std::uint64_t> bins_;
    std::uint64_t count_ = 0;
    double sum_us_ = 0.0;
};

}  // namespace troupe
