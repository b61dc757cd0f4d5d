// Every channel of the protocol under a trial's prefix (docs/PROTOCOL.md,
// "Channels"), one function a name, so that no program spells a channel by
// hand: PREFIX/NAME for the trial's own, PREFIX/ROBOT/NAME for a robot's.
// The subscription patterns are LCM's regular expressions; the prefix and the
// robots' names are plain names (channel_prefix.hpp), so they need no escaping.
#pragma once

#include "channel_prefix.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace troupe {

inline constexpr std::string_view kDefaultChannelPrefix = "TROUPE";

class Channels {
public:
    explicit Channels(std::string prefix = std::string(kDefaultChannelPrefix)) : prefix_(std::move(prefix)) {}

    const std::string& prefix() const { return prefix_; }

    // The trial's own channels.
    std::string attach() const { return under("ATTACH"); }
    std::string attach_bundled() const { return under("ATTACH_BUNDLED"); }
    std::string attach_commands_on_lane() const { return under("ATTACH_CMD_ON_LANE"); }
    std::string attach_reply() const { return under("ATTACH_REPLY"); }
    std::string detach() const { return under("DETACH"); }
    std::string data_bundle() const { return under("DATA_BUNDLE"); }
    std::string command_bundle() const { return under("CMD_BUNDLE"); }
    std::string status() const { return under("STATUS"); }
    std::string geometry() const { return under("GEOMETRY"); }
    std::string world() const { return under("WORLD"); }
    std::string event() const { return under("EVENT"); }
    std::string supervisor() const { return under("SUPERVISOR"); }
    // A re-simulation recording's own (docs/VIEWER.md, "Recording and replay"): its header, its steps' inputs, its end.
    std::string resim_header() const { return under("RESIM"); }
    std::string resim_step() const { return under("RESIM_STEP"); }
    std::string resim_end() const { return under("RESIM_END"); }

    // A robot's channels. state() is the longest (channel_prefix.hpp's kLongestRobotChannelSuffix).
    std::string data(std::string_view robot) const { return of_robot(robot, kData); }
    std::string command(std::string_view robot) const { return of_robot(robot, kCommand); }
    std::string state(std::string_view robot) const { return of_robot(robot, kState); }

    // Patterns for the same channel of every robot.
    std::string every_robots_command() const { return prefix_ + "/[^/]+/" + std::string(kCommand); }
    std::string every_robots_state() const { return prefix_ + "/[^/]+/" + std::string(kState); }
    std::string every_robots_data_and_state() const {
        return prefix_ + "/[^/]+/(" + std::string(kData) + "|" + std::string(kState) + ")";
    }

    // The robot whose DATA, CMD or STATE channel this is, if it is one.
    std::optional<std::string> robot_of_data(std::string_view channel) const { return robot_of(channel, kData); }
    std::optional<std::string> robot_of_command(std::string_view channel) const { return robot_of(channel, kCommand); }
    std::optional<std::string> robot_of_state(std::string_view channel) const { return robot_of(channel, kState); }

private:
    static constexpr std::string_view kData = "DATA", kCommand = "CMD", kState = "STATE";

    std::string under(std::string_view name) const { return prefix_ + "/" + std::string(name); }

    std::string of_robot(std::string_view robot, std::string_view name) const {
        return prefix_ + "/" + std::string(robot) + "/" + std::string(name);
    }
    // PREFIX/ROBOT/NAME -> ROBOT, with ROBOT neither empty nor holding a '/'.
    std::optional<std::string> robot_of(std::string_view channel, std::string_view name) const {
        const std::size_t fixed = prefix_.size() + name.size() + 2;
        if (channel.size() <= fixed || channel.substr(0, prefix_.size()) != prefix_ || channel[prefix_.size()] != '/' ||
            channel.substr(channel.size() - name.size()) != name || channel[channel.size() - name.size() - 1] != '/')
            return std::nullopt;
        const std::string_view robot = channel.substr(prefix_.size() + 1, channel.size() - fixed);
        if (robot.find('/') != std::string_view::npos) return std::nullopt;
        return std::string(robot);
    }

    std::string prefix_;
};

}  // namespace troupe
