// The server's sockets and its recording: the trial's LCM, the command and
// state lanes it hears (lcm_lanes.hpp), the data lanes it publishes each robot
// process's DATA on, the monitor URL for observers, and the event log that
// takes every message sent and received. Everything the server sends goes out
// through publish(); what arrives is handled by handle(). It vets nothing:
// that is robot_admission's and supervisor_service's. With a trial secret it
// signs what robots act on (DATA, bundles, STATUS, ATTACH_REPLY) on the trial's
// URL and lanes: the message, then its MAC (message_auth.hpp). The recording and
// the monitor get the message alone, as without a secret.
#pragma once

#include "event_log.hpp"
#include "lane_receiver.hpp"
#include "server_counters.hpp"
#include "server_options.hpp"

#include "message_auth.hpp"

#include <lcm/lcm-cpp.hpp>
#include <poll.h>
#include <troupe_lcm/attach_reply_t.hpp>
#include <troupe_lcm/readings_bundle_t.hpp>
#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/robot_data_t.hpp>
#include <troupe_lcm/trial_status_t.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace troupe {

// The server's messages that robots act on: with a secret each carries its MAC after it
// (docs/PROTOCOL.md, "Signed server messages"). DETACH has a MAC field of its own.
template <class Msg>
inline constexpr bool kSignedForRobots =
    std::is_same_v<Msg, troupe_lcm::robot_data_t> || std::is_same_v<Msg, troupe_lcm::readings_bundle_t> ||
    std::is_same_v<Msg, troupe_lcm::trial_status_t> || std::is_same_v<Msg, troupe_lcm::attach_reply_t>;

class ServerTransport {
public:
    // Throws std::runtime_error when the monitor, a lane or the recording cannot be opened.
    explicit ServerTransport(const ServerOptions& opt);

    bool good() { return lcm_.good(); }
    lcm::LCM& base() { return lcm_; }
    lcm::LCM* monitor() { return monitor_.get(); }
    LaneReceiver* command_lane() { return command_lane_.get(); }
    LaneReceiver* state_lane() { return state_lane_.get(); }
    const std::string& command_url() const { return command_url_; }
    const std::string& state_url() const { return state_url_; }
    bool recording() const { return recording_ != nullptr; }

    // Every message the server sends goes out here (on the trial's URL, or via a lane), and into the recording when there is one.
    template <class Msg>
    void publish(const std::string& chan, const Msg& msg, lcm::LCM* via = nullptr) {
        send(via ? *via : lcm_, chan, msg);
        if (recording_) recording_->write(chan, msg, EventLogWriter::now_us());
    }
    // Sent on via, not recorded; signed when robots act on it and there is a secret.
    template <class Msg>
    void send(lcm::LCM& via, const std::string& chan, const Msg& msg) {
        if constexpr (kSignedForRobots<Msg>) {
            if (!secret_.empty()) {
                secret_.with_mac(msg, wire_);
                via.publish(chan, wire_.data(), static_cast<unsigned>(wire_.size()));
                return;
            }
        }
        via.publish(chan, &msg);
    }
    // The bytes a signed message takes after it on the wire (0 without a secret).
    int mac_trailer_bytes() const { return secret_.empty() ? 0 : TrialSecret::kMacBytes; }
    // What observers need (geometry, snapshots, status, events) goes to the monitor too.
    template <class Msg>
    void publish_for_observers(const std::string& chan, const Msg& msg) {
        publish(chan, msg);
        if (monitor_) monitor_->publish(chan, &msg);
    }
    template <class Msg>
    void record_only(const std::string& chan, const Msg& msg) {
        if (recording_) recording_->write(chan, msg, EventLogWriter::now_us());
    }
    void record_received(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
        if (recording_) recording_->write_raw(chan, rbuf->data, rbuf->data_size, rbuf->recv_utime);
    }
    // A compact recording of a trial with a secret keeps a command whose MAC verified without it:
    // 32 random bytes a command that only the trial's secret could check, which the server has
    // checked (a fifth of such a recording). One that did not verify is kept as it came on
    // <prefix>/<robot>/CMD_REFUSED, so that no refused command, signed or not, reads as a taken one.
    bool records_verified_commands_bare() const { return compact_recording_ && !secret_.empty(); }
    // A command taken from a datagram (rbuf: recorded as it came unless bare) or from a bundle (null:
    // recorded as its robot's own CMD), once the server knows whether its MAC verified.
    void record_command(const lcm::ReceiveBuffer* rbuf, const std::string& chan, const troupe_lcm::robot_cmd_t& cmd, bool verified) {
        if (!recording_ || chan.empty()) return;
        const std::int64_t stamp = rbuf != nullptr ? rbuf->recv_utime : EventLogWriter::now_us();
        if (records_verified_commands_bare()) {
            if (verified) {
                bare_command_ = cmd;
                bare_command_.mac_size = 0;
                bare_command_.mac.clear();
                recording_->write(chan, bare_command_, stamp);
            } else if (rbuf != nullptr) {
                record_received(rbuf, chan + "_REFUSED");
            } else {
                recording_->write(chan + "_REFUSED", cmd, stamp);
            }
        } else if (rbuf == nullptr) {
            recording_->write(chan, cmd, stamp);  // a datagram's own command was recorded as it arrived
        }
    }
    // --monitor-lanes: the robots' own traffic (DATA, CMD, STATE) is copied to the monitor, so that
    // lcm-spy or lcm-logger there sees the whole trial, whatever lane each part travelled on.
    bool mirror() const { return monitor_ && monitor_lanes_; }
    void mirror_received(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
        if (mirror()) monitor_->publish(chan, rbuf->data, rbuf->data_size);
    }
    template <class Msg>
    void mirror_sent(const std::string& chan, const Msg& msg) {
        if (mirror()) monitor_->publish(chan, &msg);
    }
    // A robot's STATE: only for watching.
    void on_state(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
        record_received(rbuf, chan);
        mirror_received(rbuf, chan);
    }

    // The data lane a robot asked for, opened on first use; -1 (the base URL) when it asked for
    // none, the server has no lanes, or the URL is not one of this trial's data lanes (counted
    // refused); then refusal says why (for the attach reply's reason), except for "" asked.
    int open_data_lane(const std::string& url, ServerCounters& counters, std::string& refusal);
    // Hear robots' CMD on data lane `lane` too (for clients whose LCM joins the group of every URL
    // it publishes on: docs/PROTOCOL.md, "Commands on the data lane"); false and why when its
    // socket cannot be opened. The lane's handlers are those given to on_lane_commands.
    bool hear_commands_on(int lane, std::string& refusal);
    void on_lane_commands(std::function<void(LaneReceiver&)> subscribe) { subscribe_lane_commands_ = std::move(subscribe); }
    // The LCM that carries DATA on lane (-1: the base URL).
    lcm::LCM& data_lcm(int lane) { return lane < 0 ? lcm_ : *data_lanes_[static_cast<std::size_t>(lane)]; }

    // LCM queues at most 30 messages per subscription before it drops; a round's commands (and an
    // attach burst) come all at once, so their queues hold a team's worth (team_size robots).
    void deepen(lcm::Subscription* s, std::size_t team_size);
    void team_grew(std::size_t team_size);

    // Waits up to timeout_ms for traffic on the trial's LCM, its lanes and the monitor's (those
    // there are) and handles what came; returns how many messages were handled.
    int handle(int timeout_ms);
    int handle(std::chrono::microseconds timeout);
    // What is waiting now, for a bounded time: under a flood something is always waiting, and a
    // drain to the end would keep the server from its robots for as long as the flood lasts.
    void drain();

    // The counters as reported: datagrams on the lanes that are not whole LCM messages count as
    // garbled (LCM drops them unseen on the base URL), and the kernel's drops on the command lane.
    ServerCounters reported(const ServerCounters& counters) const;
    // The kernel's drops on the sockets robots' commands come in on: the command lane and the data lanes heard.
    std::int64_t command_lane_drops() const;

private:
    const std::string lcm_url_;
    const bool monitor_lanes_;
    const TrialSecret secret_;
    bool compact_recording_ = false;
    troupe_lcm::robot_cmd_t bare_command_{};
    std::vector<std::uint8_t> wire_;  // a signed message's payload, kept for its capacity
    lcm::LCM lcm_;
    std::unique_ptr<EventLogWriter> recording_;
    std::unique_ptr<lcm::LCM> monitor_;  // --monitor-url: observers' own LCM, out of the trial's traffic
    // Lanes: robots' CMD comes in on the command lane, their STATE on the state lane (heard
    // only when recorded or mirrored), each read in the server's own thread (lane_receiver.hpp).
    std::string command_url_;  // "" = no lanes (the base URL is not udpm, or --no-lanes)
    std::string state_url_;
    std::unique_ptr<LaneReceiver> command_lane_;
    std::unique_ptr<LaneReceiver> state_lane_;
    std::vector<std::unique_ptr<lcm::LCM>> data_lanes_;  // publish-only, opened when a robot first asks
    std::vector<std::unique_ptr<LaneReceiver>> lane_commands_;  // by data lane: heard for commands once a robot asks
    std::vector<LaneReceiver*> lanes_heard_;                    // those opened, in the order they were
    std::function<void(LaneReceiver&)> subscribe_lane_commands_;
    // handle()'s poll list when lanes are heard for commands: made again when lanes_heard_ grows.
    std::vector<pollfd> poll_fds_;
    std::vector<lcm::LCM*> poll_instances_;
    std::vector<LaneReceiver*> poll_lanes_;
    std::size_t polled_lanes_ = 0;
    std::vector<lcm::Subscription*> team_queues_;
};

}  // namespace troupe
