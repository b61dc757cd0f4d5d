// The client side of bundled readings (docs/PROTOCOL.md, "Bundled readings"):
// one subscription per process to <prefix>/DATA_BUNDLE on its data lane, each
// bundle decoded once and every robot's readings in it handed to that robot's
// link, as though they had come on its own DATA channel. Readings of robots
// not of this process (two processes sharing a lane) are passed over. With a
// secret a bundle is taken only with its MAC after it (message_auth.hpp), and
// each robot's readings in it are then vetted by its link as a DATA is.
#pragma once

#include "client_lanes.hpp"
#include "robot_link.hpp"

#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/readings_bundle_t.hpp>

#include <string>
#include <unordered_map>

namespace troupe::client {

class BundleReader {
public:
    // Hears bundles on the lanes' data lane; without a data lane there are none to hear.
    BundleReader(ClientLanes& lanes, const std::string& channel_prefix, TrialSecret secret = {});
    BundleReader(const BundleReader&) = delete;
    BundleReader& operator=(const BundleReader&) = delete;

    // The link that takes its robot's readings from bundles (it stays valid as long as this reader).
    void add(RobotLink& link);
    // The bundles dropped, unsigned or with a bad MAC (replays are counted by the links).
    const ServerMessageDrops& drops() const { return drops_; }

private:
    void on_bundle(const lcm::ReceiveBuffer* rbuf, const std::string& channel);

    TrialSecret secret_;
    ServerMessageDrops drops_;
    std::unordered_map<std::string, RobotLink*> links_;
    troupe_lcm::readings_bundle_t bundle_{};
};

}  // namespace troupe::client
