// What both ends do with every datagram they receive: decode it as the
// channel's type, treating any failure (a short or foreign buffer, a bad
// fingerprint, a throw) as garbled rather than trusting it.
#pragma once

#include "lane_receiver.hpp"

#include <lcm/lcm-cpp.hpp>
#include <poll.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <initializer_list>

namespace troupe {

template <class Msg>
bool decode_message(const void* data, std::size_t size, Msg& msg) {
    try {
        return msg.decode(data, 0, static_cast<int>(size)) >= 0;
    } catch (...) {
        return false;
    }
}

template <class Msg>
bool decode_message(const lcm::ReceiveBuffer* rbuf, Msg& msg) {
    return decode_message(rbuf->data, rbuf->data_size, msg);
}

// Waits up to timeout for traffic on any of the LCM instances and lanes given
// (null ones are skipped) and handles what came: one message from each LCM
// instance that has some, every datagram waiting on each lane. Returns how many
// were handled. A process on a trial's lanes hears several URLs. The wait is
// to the microsecond (ppoll): lock-step resends are due a millisecond or less
// after a round begins.
inline int handle_any(std::initializer_list<lcm::LCM*> instances, std::initializer_list<LaneReceiver*> lanes,
                      std::chrono::microseconds timeout) {
    constexpr nfds_t kMaxPolled = 8;
    pollfd fds[kMaxPolled];
    lcm::LCM* polled_lcm[kMaxPolled] = {};
    LaneReceiver* polled_lane[kMaxPolled] = {};
    nfds_t n = 0;
    for (lcm::LCM* l : instances)
        if (l && n < kMaxPolled) {
            polled_lcm[n] = l;
            fds[n++] = {l->getFileno(), POLLIN, 0};
        }
    for (LaneReceiver* l : lanes)
        if (l && n < kMaxPolled) {
            polled_lane[n] = l;
            fds[n++] = {l->getFileno(), POLLIN, 0};
        }
    const std::int64_t us = std::max<std::int64_t>(0, timeout.count());
    const timespec wait{static_cast<time_t>(us / 1000000), static_cast<long>((us % 1000000) * 1000)};
    if (n == 0 || ::ppoll(fds, n, &wait, nullptr) <= 0) return 0;
    int handled = 0;
    for (nfds_t k = 0; k < n; ++k) {
        if (!(fds[k].revents & POLLIN)) continue;
        if (polled_lcm[k]) handled += polled_lcm[k]->handle() == 0;
        else handled += std::max(0, polled_lane[k]->handle());
    }
    return handled;
}

inline int handle_any(std::initializer_list<lcm::LCM*> instances, std::initializer_list<LaneReceiver*> lanes, int timeout_ms) {
    return handle_any(instances, lanes, std::chrono::microseconds(std::int64_t{timeout_ms} * 1000));
}

// A positive 63-bit nonce from the kernel (trial ids, client nonces): never
// from a simulation stream, so that it cannot disturb a trial's randomness.
inline std::int64_t random_nonce() {
    std::int64_t n = 0;
    std::ifstream("/dev/urandom", std::ios::binary).read(reinterpret_cast<char*>(&n), sizeof n);
    n &= 0x7fffffffffffffffLL;
    return n == 0 ? 1 : n;
}

}  // namespace troupe
