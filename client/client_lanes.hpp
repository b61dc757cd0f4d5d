// A robot process's LCM instances: the trial's base URL (control: attach,
// STATUS, DETACH), the data lane its robots' DATA arrives on, and the command
// and state lanes the server names in its attach reply for their CMD and
// STATE (common/lcm_lanes.hpp). Without a data lane every part is the base URL,
// the protocol of one URL. The robots of one process share these instances.
#pragma once

#include "lane_receiver.hpp"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <memory>
#include <string>

namespace troupe::client {

class ClientLanes {
public:
    // base: the trial's URL as given ("" = LCM's default); data_url: "" for none.
    // commands_on_data_lane: ask the server to hear the robots' CMD on the data lane
    // (docs/PROTOCOL.md, "Commands on the data lane").
    ClientLanes(lcm::LCM& base, std::string base_url, std::string data_url = "", bool commands_on_data_lane = false);
    ClientLanes(const ClientLanes&) = delete;
    ClientLanes& operator=(const ClientLanes&) = delete;

    // False (and why) when the data lane could not be opened.
    bool good(std::string& why) const;

    lcm::LCM& control() { return base_; }
    // The data lane, read in the handling thread (lane_receiver.hpp); null without one.
    LaneReceiver* data() { return data_.get(); }
    const std::string& data_url() const { return data_url_; }
    bool commands_on_data_lane() const { return commands_on_data_lane_ && data_; }

    // Where to send commands, given the command URL of an attach reply: the
    // command lane when it is this trial's, or this process's own data lane when
    // the reply names it (each opened on first use, publish-only), else the base.
    lcm::LCM& command(const std::string& url);
    // Where to send STATE, given the state URL of an attach reply (likewise).
    lcm::LCM& state(const std::string& url);

    // Waits up to timeout_ms for traffic on the base and the data lane and
    // handles what came; returns how many messages were handled.
    int handle(int timeout_ms);
    int handle(std::chrono::microseconds timeout);

private:
    lcm::LCM& base_;
    std::string base_url_;
    std::string data_url_;
    std::unique_ptr<LaneReceiver> data_;
    bool commands_on_data_lane_ = false;
    std::unique_ptr<lcm::LCM> command_;
    std::unique_ptr<lcm::LCM> lane_command_;
    std::unique_ptr<lcm::LCM> state_;
};

}  // namespace troupe::client
