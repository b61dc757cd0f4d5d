#include "client_lanes.hpp"

#include "lcm_lanes.hpp"
#include "receive.hpp"

namespace troupe::client {

ClientLanes::ClientLanes(lcm::LCM& base, std::string base_url, std::string data_url, bool commands_on_data_lane)
    : base_(base), base_url_(std::move(base_url)), data_url_(std::move(data_url)), commands_on_data_lane_(commands_on_data_lane) {
    if (!data_url_.empty()) data_ = std::make_unique<LaneReceiver>(with_receive_buffer(data_url_, kLaneReceiveBufferBytes));
}

bool ClientLanes::good(std::string& why) const {
    if (!data_url_.empty() && data_lane_of(base_url_, data_url_) < 0) {
        why = "'" + data_url_ + "' is not a data lane of '" + effective_lcm_url(base_url_) + "'";
        return false;
    }
    if (data_ && !data_->good()) {
        why = "cannot open the data lane: " + data_->error();
        return false;
    }
    return true;
}

namespace {

// A lane this process only publishes on (never subscribed, so it never hears the team),
// opened on first use; the base when the URL is not the lane our own base URL implies.
lcm::LCM& publish_lane(std::unique_ptr<lcm::LCM>& lane, const std::string& url, const std::string& expected, lcm::LCM& base) {
    if (url.empty() || url != expected) return base;  // a reply cannot point our messages elsewhere
    if (!lane) {
        lane = std::make_unique<lcm::LCM>(url);
        if (!lane->good()) {
            lane.reset();
            return base;
        }
    }
    return *lane;
}

}  // namespace

lcm::LCM& ClientLanes::command(const std::string& url) {
    // The reply names the lane by the server's URL for it, whose options may differ from ours.
    if (commands_on_data_lane() && !url.empty() && data_lane_of(base_url_, url) >= 0 &&
        data_lane_of(base_url_, url) == data_lane_of(base_url_, data_url_))
        return publish_lane(lane_command_, data_url_, data_url_, base_);
    return publish_lane(command_, url, command_lane_url(base_url_), base_);
}

lcm::LCM& ClientLanes::state(const std::string& url) { return publish_lane(state_, url, state_lane_url(base_url_), base_); }

int ClientLanes::handle(int timeout_ms) { return handle_any({&base_}, {data_.get()}, timeout_ms); }

int ClientLanes::handle(std::chrono::microseconds timeout) { return handle_any({&base_}, {data_.get()}, timeout); }

}  // namespace troupe::client
