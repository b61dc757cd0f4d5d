// Opens the trial's sockets and recording once, at construction, so that a bad
// URL or an unwritable recording is an error before any robot is served.
#include "server_transport.hpp"

#include "lcm_lanes.hpp"
#include "receive.hpp"

#include <chrono>
#include <stdexcept>

namespace troupe {

namespace {
constexpr auto kDrainBudget = std::chrono::milliseconds(20);
int team_queue_capacity(std::size_t team_size) { return 4 * static_cast<int>(team_size) + 64; }
}  // namespace

ServerTransport::ServerTransport(const ServerOptions& opt)
    : lcm_url_(opt.lcm_url), monitor_lanes_(opt.monitor_lanes), lcm_(url_to_listen_on(opt.lcm_url)) {
    if (!opt.record_path.empty()) recording_ = std::make_unique<EventLogWriter>(opt.record_path);
    if (!opt.monitor_url.empty()) {
        monitor_ = std::make_unique<lcm::LCM>(opt.monitor_url);
        if (!monitor_->good()) throw std::runtime_error("cannot open the monitor LCM at '" + opt.monitor_url + "'");
    }
    if (opt.lanes) {
        command_url_ = command_lane_url(opt.lcm_url);
        if (!command_url_.empty()) {
            command_lane_ = std::make_unique<LaneReceiver>(with_receive_buffer(command_url_, kLaneReceiveBufferBytes));
            if (!command_lane_->good()) throw std::runtime_error("cannot open the command lane: " + command_lane_->error());
            state_url_ = state_lane_url(opt.lcm_url);
            if (recording_ || mirror()) {
                state_lane_ = std::make_unique<LaneReceiver>(with_receive_buffer(state_url_, kLaneReceiveBufferBytes));
                if (!state_lane_->good()) throw std::runtime_error("cannot open the state lane: " + state_lane_->error());
            }
        }
        data_lanes_.resize(kMaxDataLanes);
    }
}

int ServerTransport::open_data_lane(const std::string& url, ServerCounters& counters) {
    if (url.empty() || !command_lane_) return -1;
    const int lane = data_lane_of(lcm_url_, url);
    if (lane < 0) {
        ++counters.refused_lanes;
        return -1;
    }
    auto& slot = data_lanes_[static_cast<std::size_t>(lane)];
    if (!slot) {
        // Publish-only: never subscribed, so the server does not hear its own DATA.
        slot = std::make_unique<lcm::LCM>(url);
        if (!slot->good()) {
            slot.reset();
            ++counters.refused_lanes;
            return -1;
        }
    }
    return lane;
}

void ServerTransport::deepen(lcm::Subscription* s, std::size_t team_size) {
    if (!s) return;
    s->setQueueCapacity(team_queue_capacity(team_size));
    team_queues_.push_back(s);
}

void ServerTransport::team_grew(std::size_t team_size) {
    for (lcm::Subscription* s : team_queues_) s->setQueueCapacity(team_queue_capacity(team_size));
}

int ServerTransport::handle(int timeout_ms) { return handle(std::chrono::microseconds(std::int64_t{timeout_ms} * 1000)); }

int ServerTransport::handle(std::chrono::microseconds timeout) {
    return handle_any({&lcm_, monitor_.get()}, {command_lane_.get(), state_lane_.get()}, timeout);
}

void ServerTransport::drain() {
    const auto until = std::chrono::steady_clock::now() + kDrainBudget;
    while (handle(0) > 0 && std::chrono::steady_clock::now() < until) {}
}

ServerCounters ServerTransport::reported(const ServerCounters& counters) const {
    ServerCounters c = counters;
    for (const LaneReceiver* lane : {command_lane_.get(), state_lane_.get()})
        if (lane) c.garbled += lane->counters().not_lcm + lane->counters().fragments;
    c.dropped = command_lane_drops();
    return c;
}

}  // namespace troupe
