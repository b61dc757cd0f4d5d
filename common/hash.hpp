// The one hash of the project: 64-bit FNV-1a (stream names to seed material,
// resume keys, file digests, the state hash of a trial), and the one way its
// values are written out (16 hex digits).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace troupe {

inline constexpr std::uint64_t kFnvOffsetBasis = 0xcbf29ce484222325ULL;

constexpr std::uint64_t fnv1a64(std::string_view text, std::uint64_t hash = kFnvOffsetBasis) {
    for (unsigned char c : text) {
        hash ^= c;
        hash *= 0x100000001b3ULL;
    }
    return hash;
}

inline std::uint64_t fnv1a64_bytes(const void* data, std::size_t size, std::uint64_t hash = kFnvOffsetBasis) {
    return fnv1a64(std::string_view(static_cast<const char*>(data), size), hash);
}

// Sixteen lower-case hex digits, zero-padded.
inline std::string hex16(std::uint64_t v) {
    std::string out(16, '0');
    for (int i = 15; i >= 0; --i, v >>= 4) out[static_cast<std::size_t>(i)] = "0123456789abcdef"[v & 0xF];
    return out;
}

}  // namespace troupe
