// The channel prefix of a trial (--channel-prefix): every channel is PREFIX/...,
// and the prefix goes into LCM subscription patterns, which are regular
// expressions, so it must be a plain name.
#pragma once

#include "plain_name.hpp"

#include <cstddef>
#include <string>

namespace troupe {

inline constexpr std::size_t kMaxChannelPrefixChars = 32;  // LCM allows channel names of 63 characters in all

// "" when prefix is a usable channel prefix, else what is wrong with it.
inline std::string channel_prefix_error(const std::string& prefix) {
    if (prefix.empty()) return "the channel prefix is empty";
    if (prefix.size() > kMaxChannelPrefixChars)
        return "'" + prefix + "' is longer than " + std::to_string(kMaxChannelPrefixChars) + " characters";
    if (!is_plain_name(prefix))
        return "'" + prefix + "' may hold only letters, digits, '_' and '-' (it is part of LCM's channel patterns)";
    return "";
}

}  // namespace troupe
