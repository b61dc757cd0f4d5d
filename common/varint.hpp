// Unsigned LEB128 ("varint"): 7 bits a byte, low first, the top bit set on
// every byte but the last. The compact recording format and a re-simulation
// recording's inputs write their counts and lengths so.
#pragma once

#include <cstdint>
#include <vector>

namespace troupe {

inline void put_varint(std::vector<std::uint8_t>& out, std::uint64_t v) {
    while (v >= 0x80) {
        out.push_back(static_cast<std::uint8_t>(v | 0x80));
        v >>= 7;
    }
    out.push_back(static_cast<std::uint8_t>(v));
}

}  // namespace troupe
