// The channel prefix of a trial (--channel-prefix) and the robot names that go
// under it: every channel is PREFIX/... or PREFIX/ROBOT/..., and both go into
// LCM subscription patterns, which are regular expressions, so both must be
// plain names; LCM refuses a channel name longer than 63 characters, so a
// robot's longest channel (PREFIX/ROBOT/STATE) must fit in that.
#pragma once

#include "plain_name.hpp"

#include <cstddef>
#include <string>
#include <string_view>

namespace troupe {

inline constexpr std::size_t kMaxLcmChannelChars = 63;     // LCM's own limit on a channel name
inline constexpr std::size_t kMaxChannelPrefixChars = 32;
// Of a robot's channels (PREFIX/ROBOT/DATA, /CMD, /STATE: Channels in channels.hpp) the longest ends so.
inline constexpr std::string_view kLongestRobotChannelSuffix = "/STATE";

// The length of the longest channel the robot's name goes into under prefix.
inline std::size_t longest_robot_channel_chars(std::string_view prefix, std::string_view robot) {
    return prefix.size() + 1 + robot.size() + kLongestRobotChannelSuffix.size();
}

// The longest robot name whose channels fit under prefix.
inline constexpr std::size_t max_robot_name_chars(std::size_t prefix_chars) {
    const std::size_t fixed = prefix_chars + 1 + kLongestRobotChannelSuffix.size();
    return fixed < kMaxLcmChannelChars ? kMaxLcmChannelChars - fixed : 0;
}
// The longest a robot's name may be under any prefix (the shortest prefix is one character).
inline constexpr std::size_t kMaxRobotNameChars = max_robot_name_chars(1);

// "" when prefix is a usable channel prefix, else what is wrong with it.
inline std::string channel_prefix_error(const std::string& prefix) {
    if (prefix.empty()) return "the channel prefix is empty";
    if (prefix.size() > kMaxChannelPrefixChars)
        return "'" + prefix + "' is longer than " + std::to_string(kMaxChannelPrefixChars) + " characters";
    if (!is_plain_name(prefix))
        return "'" + prefix + "' may hold only letters, digits, '_' and '-' (it is part of LCM's channel patterns)";
    return "";
}

// "" when name can be a robot's under prefix, else what is wrong with it.
inline std::string robot_name_error(std::string_view prefix, const std::string& name) {
    if (name.empty()) return "a robot's name is empty";
    if (!is_plain_name(name))
        return "'" + name + "' may hold only letters, digits, '_' and '-' (a robot's name is part of LCM channel names)";
    if (longest_robot_channel_chars(prefix, name) > kMaxLcmChannelChars)
        return "'" + name + "' is " + std::to_string(name.size()) + " characters; its channel " + std::string(prefix) + "/" + name +
               std::string(kLongestRobotChannelSuffix) + " would be longer than LCM's " + std::to_string(kMaxLcmChannelChars) +
               ", so with the channel prefix '" + std::string(prefix) + "' a robot's name has at most " +
               std::to_string(max_robot_name_chars(prefix.size())) + " characters";
    return "";
}

}  // namespace troupe
