// What both ends do with every datagram they receive: decode it as the
// channel's type, treating any failure (a short or foreign buffer, a bad
// fingerprint, a throw) as garbled rather than trusting it.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <cstddef>
#include <cstdint>
#include <fstream>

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

// A positive 63-bit nonce from the kernel (trial ids, client nonces): never
// from a simulation stream, so that it cannot disturb a trial's randomness.
inline std::int64_t random_nonce() {
    std::int64_t n = 0;
    std::ifstream("/dev/urandom", std::ios::binary).read(reinterpret_cast<char*>(&n), sizeof n);
    n &= 0x7fffffffffffffffLL;
    return n == 0 ? 1 : n;
}

}  // namespace troupe
