// What both ends do with every datagram they receive: decode it as the
// channel's type, treating any failure (a short or foreign buffer, a bad
// fingerprint, a throw) as garbled rather than trusting it.
#pragma once

#include <lcm/lcm-cpp.hpp>
#include <poll.h>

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

// Waits up to timeout_ms for traffic on any of the LCM instances given (null
// ones are skipped) and handles one message from each that has some; returns
// how many were handled. A process on a trial's lanes hears several URLs.
inline int handle_any(std::initializer_list<lcm::LCM*> instances, int timeout_ms) {
    pollfd fds[8];
    lcm::LCM* polled[8];
    nfds_t n = 0;
    for (lcm::LCM* l : instances)
        if (l && n < 8) {
            polled[n] = l;
            fds[n++] = {l->getFileno(), POLLIN, 0};
        }
    if (n == 1) return polled[0]->handleTimeout(timeout_ms) > 0 ? 1 : 0;
    if (n == 0 || ::poll(fds, n, timeout_ms) <= 0) return 0;
    int handled = 0;
    for (nfds_t k = 0; k < n; ++k)
        if (fds[k].revents & POLLIN) handled += polled[k]->handle() == 0;
    return handled;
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
