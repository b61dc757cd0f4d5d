// Bundled readings (docs/PROTOCOL.md, "Bundled readings"): the readings of
// the robots that asked for bundles, gathered per data lane into
// readings_bundle_t messages, each at most one LCM datagram, so that a
// process with many robots receives a step in a few datagrams instead of one
// per robot. A robot's readings are filled in place (their vectors keep their
// capacity from step to step); a bundle goes out when the next robot would not
// fit, and the rest at the end of the round. Recording and mirroring still see
// one robot_data_t per robot, as without bundles.
#pragma once

#include "server_transport.hpp"

#include <troupe_lcm/readings_bundle_t.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace troupe {

// The largest encoded bundle (its fingerprint included) that LCM sends as one datagram,
// less the channel's name (and, with a secret, the MAC after it): LCM's short-message
// limit is 65,499 bytes of channel, NUL and payload.
inline constexpr std::int64_t kBundleDatagramBytes = 65499;

class ReadingsBundles {
public:
    ReadingsBundles(ServerTransport& net, std::string bundle_channel) : net_(net), channel_(std::move(bundle_channel)) {}

    // A new round of readings for the trial's step.
    void begin(std::int64_t trial_id, std::int64_t step);
    // Robot readings to be filled for data lane `lane` (>= 0); add() then takes them.
    troupe_lcm::robot_data_t& next(int lane);
    // Takes the readings next(lane) gave, under the robot's DATA channel (for the recording and the mirror).
    void add(int lane, const std::string& data_channel);
    // Sends every bundle not yet sent.
    void flush();

private:
    struct Lane {
        troupe_lcm::readings_bundle_t msg{};
        std::int64_t bytes = 0;  // encoded size of the bundle so far
        bool open = false;
    };
    void send(int lane);

    ServerTransport& net_;
    std::string channel_;
    std::vector<Lane> lanes_;
    std::int64_t trial_id_ = 0, step_ = 0;
    troupe_lcm::robot_data_t spare_{};
};

}  // namespace troupe
