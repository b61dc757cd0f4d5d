// Bundled commands (docs/PROTOCOL.md, "Bundled readings"): the commands a
// process's robots decide in one pass, gathered into commands_bundle_t
// messages of at most one datagram each and sent on the command lane when the
// pass is over, instead of one datagram per robot. Only for a process whose
// robots asked for bundled readings (a server that sends bundles takes them).
#pragma once

#include "channels.hpp"

#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/commands_bundle_t.hpp>
#include <troupe_lcm/robot_cmd_t.hpp>

#include <cstdint>
#include <string>

namespace troupe::client {

class CommandBundle {
public:
    explicit CommandBundle(const std::string& channel_prefix) : channel_(Channels(channel_prefix).command_bundle()) {}

    // A command to go out on `via` (the command lane) with the others of this pass.
    void add(lcm::LCM& via, const troupe_lcm::robot_cmd_t& cmd);
    // Sends what was added since the last flush.
    void flush();

private:
    std::string channel_;
    lcm::LCM* via_ = nullptr;
    troupe_lcm::commands_bundle_t msg_{};
    std::int64_t bytes_ = 0;
};

}  // namespace troupe::client
