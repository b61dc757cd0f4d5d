// When to send a lock-step message again that may have been lost: a
// retransmission timeout (RTO) from the measured round trip, as TCP computes
// its own (RFC 6298): a smoothed round trip (SRTT) and its mean deviation
// (RTTVAR), RTO = SRTT + max(G, 4 RTTVAR) with G the lower bound (RFC 6298's
// clock granularity: a margin however steady the round trip), and at least
// 2 SRTT, at most the upper bound, doubled after each resend of the same message. One timer per robot on each side: the server
// times a robot's answer to its DATA, a robot the next step after its command.
//
// Samples come only from rounds that needed no resend (Karn's rule: an answer
// to a resent message cannot say which copy it answers). As TCP keeps that
// rule, a round after one that needed copies starts backed off, but by two
// doublings at most (a team that loses datagrams at random must not stay
// backed off), until a round needs none; and after kLossyRounds rounds in a
// row that needed copies, the time from the first copy to the answer is taken
// as a sample all the same (too long, if anything): a robot that became slower
// for good is then measured, not resent to every round.
//
// Plain arithmetic on microseconds; no clock of its own, so it is tested
// without one.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>

namespace troupe {

class RetransmitTimer {
public:
    using Micros = std::chrono::microseconds;

    // initial: the timeout before any sample (and the upper bound); lowest: the lower bound.
    RetransmitTimer(Micros initial, Micros lowest) : max_(std::max(initial, lowest)), min_(std::min(initial, lowest)) {}

    // A round trip measured on a message sent once.
    void sample(Micros rtt) {
        const double r = static_cast<double>(std::max<std::int64_t>(0, rtt.count()));
        if (samples_ == 0) {
            srtt_us_ = r;
            rttvar_us_ = r / 2.0;
        } else {
            // RFC 6298's gains: 1/4 for the deviation (computed first, against the old SRTT), 1/8 for the mean.
            rttvar_us_ = 0.75 * rttvar_us_ + 0.25 * (r > srtt_us_ ? r - srtt_us_ : srtt_us_ - r);
            srtt_us_ = 0.875 * srtt_us_ + 0.125 * r;
        }
        ++samples_;
    }

    static constexpr int kMaxBackoff = 2;   // doublings carried into the next round, at most
    static constexpr int kLossyRounds = 8;  // rounds in a row with copies, then one is measured all the same

    // A round's end: its answer came `since_first` after the first copy was sent, `copies` copies after it.
    void round_done(Micros since_first, int copies) {
        if (copies == 0) {
            sample(since_first);
            backoff_ = 0;
            lossy_rounds_ = 0;
            return;
        }
        backoff_ = std::min(kMaxBackoff, backoff_ + copies);
        if (++lossy_rounds_ >= kLossyRounds) {
            sample(since_first);
            lossy_rounds_ = 0;
        }
    }

    // How long to wait for an answer to a message sent `resends` times already in this round (0: the
    // first copy), the backoff carried from the rounds before included.
    Micros timeout(int resends = 0) const {
        resends += backoff_;
        const double g = static_cast<double>(min_.count());
        // Never less than twice the smoothed round trip either: where a round trip is long (a process of many robots
        // on a busy machine) its spread is wide too, and a copy sent early costs both ends what it cost to send once.
        const double base =
            samples_ == 0 ? static_cast<double>(max_.count()) : std::max(srtt_us_ + std::max(g, 4.0 * rttvar_us_), 2.0 * srtt_us_);
        double t = std::min(base, static_cast<double>(max_.count()));
        for (int k = 0; k < resends && t < static_cast<double>(max_.count()); ++k) t *= 2.0;
        return Micros(static_cast<std::int64_t>(std::min(t, static_cast<double>(max_.count()))));
    }

    std::int64_t samples() const { return samples_; }
    int backoff() const { return backoff_; }
    double smoothed_us() const { return srtt_us_; }
    double deviation_us() const { return rttvar_us_; }
    Micros lowest() const { return min_; }
    Micros highest() const { return max_; }

private:
    Micros max_, min_;
    double srtt_us_ = 0.0, rttvar_us_ = 0.0;
    std::int64_t samples_ = 0;
    int backoff_ = 0;
    int lossy_rounds_ = 0;
};

}  // namespace troupe
