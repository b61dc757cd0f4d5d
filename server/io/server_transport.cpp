// Opens the trial's sockets and recording once, at construction, so that a bad
// URL or an unwritable recording is an error before any robot is served.
#include "server_transport.hpp"

#include "lcm_lanes.hpp"
#include "receive.hpp"

#include <poll.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace troupe {

namespace {
constexpr auto kDrainBudget = std::chrono::milliseconds(20);
int team_queue_capacity(std::size_t team_size) { return 4 * static_cast<int>(team_size) + 64; }
}  // namespace

ServerTransport::ServerTransport(const ServerOptions& opt)
    : lcm_url_(opt.lcm_url), monitor_lanes_(opt.monitor_lanes), secret_(opt.secret), lcm_(url_to_listen_on(opt.lcm_url)) {
    if (!opt.record_path.empty() && !resim_recording_path(opt.record_path)) {  // a .trec is the trial's inputs (ArenaServer)
        recording_ = std::make_unique<EventLogWriter>(opt.record_path);
        compact_recording_ = compact_recording_path(opt.record_path);
    }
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
        lane_commands_.resize(kMaxDataLanes);
    }
}

int ServerTransport::open_data_lane(const std::string& url, ServerCounters& counters, std::string& refusal) {
    if (url.empty()) return -1;
    if (!command_lane_) {
        refusal = "the data lane was not opened: this server serves every robot on its base URL (--no-lanes, or a URL that is not udpm)";
        return -1;
    }
    const DataLaneMatch match = match_data_lane(lcm_url_, url);
    if (match.lane < 0) {
        ++counters.refused_lanes;
        refusal = "the data lane was refused, DATA comes on the base URL: " + match.why;
        return -1;
    }
    auto& slot = data_lanes_[static_cast<std::size_t>(match.lane)];
    if (!slot) {
        // Publish-only: never subscribed, so the server does not hear its own DATA. Opened at the
        // trial's own URL for the lane, its ttl whatever the request said.
        slot = std::make_unique<lcm::LCM>(data_lane_url(lcm_url_, match.lane));
        if (!slot->good()) {
            slot.reset();
            ++counters.refused_lanes;
            refusal = "the data lane was refused, DATA comes on the base URL: the server could not open " + data_lane_url(lcm_url_, match.lane);
            return -1;
        }
    }
    return match.lane;
}

bool ServerTransport::hear_commands_on(int lane, std::string& refusal) {
    auto& slot = lane_commands_[static_cast<std::size_t>(lane)];
    if (slot) return true;
    const std::string url = data_lane_url(lcm_url_, lane);
    auto receiver = std::make_unique<LaneReceiver>(with_receive_buffer(url, kLaneReceiveBufferBytes));
    if (!receiver->good()) {
        refusal = "commands are heard on the command lane: the server could not listen on " + url + " (" + receiver->error() + ")";
        return false;
    }
    if (subscribe_lane_commands_) subscribe_lane_commands_(*receiver);
    slot = std::move(receiver);
    lanes_heard_.push_back(slot.get());
    return true;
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
    if (lanes_heard_.empty())
        return handle_any({&lcm_, monitor_.get()}, {command_lane_.get(), state_lane_.get()}, timeout);
    // With data lanes heard for commands too (more sockets than handle_any polls): one wait over all, the
    // list of sockets made again only when a lane was added (not on every wait of a round).
    if (polled_lanes_ != lanes_heard_.size()) {
        poll_fds_.clear();
        poll_instances_.clear();
        poll_lanes_.clear();
        for (lcm::LCM* l : {&lcm_, monitor_.get()})
            if (l) {
                poll_fds_.push_back({l->getFileno(), POLLIN, 0});
                poll_instances_.push_back(l);
            }
        for (LaneReceiver* l : {command_lane_.get(), state_lane_.get()})
            if (l) poll_lanes_.push_back(l);
        poll_lanes_.insert(poll_lanes_.end(), lanes_heard_.begin(), lanes_heard_.end());
        for (LaneReceiver* l : poll_lanes_) poll_fds_.push_back({l->getFileno(), POLLIN, 0});
        polled_lanes_ = lanes_heard_.size();
    }
    const std::int64_t us = std::max<std::int64_t>(0, timeout.count());
    const timespec wait{static_cast<time_t>(us / 1000000), static_cast<long>((us % 1000000) * 1000)};
    for (pollfd& f : poll_fds_) f.revents = 0;
    if (::ppoll(poll_fds_.data(), poll_fds_.size(), &wait, nullptr) <= 0) return 0;
    int handled = 0;
    for (std::size_t k = 0; k < poll_fds_.size(); ++k) {
        if (!(poll_fds_[k].revents & POLLIN)) continue;
        if (k < poll_instances_.size()) handled += poll_instances_[k]->handle() == 0;
        else handled += std::max(0, poll_lanes_[k - poll_instances_.size()]->handle());
    }
    return handled;
}

std::int64_t ServerTransport::command_lane_drops() const {
    std::int64_t dropped = command_lane_ ? command_lane_->counters().dropped : 0;
    for (const LaneReceiver* lane : lanes_heard_) dropped += lane->counters().dropped;
    return dropped;
}

void ServerTransport::drain() {
    const auto until = std::chrono::steady_clock::now() + kDrainBudget;
    while (handle(0) > 0 && std::chrono::steady_clock::now() < until) {}
}

ServerCounters ServerTransport::reported(const ServerCounters& counters) const {
    ServerCounters c = counters;
    for (const LaneReceiver* lane : {command_lane_.get(), state_lane_.get()})
        if (lane) c.garbled += lane->counters().not_lcm + lane->counters().fragments;
    // Not their fragments: those are the server's own DATA of a robot whose readings take more than a datagram.
    for (const LaneReceiver* lane : lanes_heard_) c.garbled += lane->counters().not_lcm;
    c.dropped = command_lane_drops();
    return c;
}

}  // namespace troupe
