// The server's side of every robot's link: attached or not, answered the
// current lock-step round or not, its client's nonce (and, with a trial
// secret, the nonces of its attachments that have ended), its channel names
// and its data lane. A robot is found by name or by command channel in
// constant time, and a countdown says how many attached robots the round
// still waits for, so the server's work per round is linear in the team.
#pragma once

#include "channels.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace troupe {

class RobotLinks {
public:
    using Clock = std::chrono::steady_clock;

    struct Link {
        bool attached = false;
        bool answered = false;
        std::int64_t client_nonce = 0;
        Clock::time_point last_command{};
        std::int64_t answered_step = -1;  // lock-step: the step of the last command accepted from it
        std::int64_t first_step = 0;      // the step of the attachment's first DATA (its reply's step)
        // The nonces of its attachments that have ended (detached or replaced), kept when the links
        // keep them: one attachment per nonce, so that a recorded attach request cannot bring the robot back.
        std::unordered_set<std::int64_t> ended_nonces;
        bool killed = false;  // a scripted robot_fail (kill) took its process, and no robot_recover has yet
        // Lock-step: its commands refused in the round in progress (wrong trial, wrong step, ...),
        // and why the last one was, so that a robot detached at its deadline is told why.
        int refused_in_round = 0;
        std::string last_refusal;
        int lane = -1;             // data lane its DATA goes out on (-1: the base URL)
        bool bundled = false;      // its DATA goes out in readings_bundle_t on its lane (it attached on ATTACH_BUNDLED)
        bool commands_on_lane = false;  // the server hears its CMD on its data lane (it attached on ATTACH_CMD_ON_LANE)
        // The steps whose DATA its last detached attachment was sent (first, last; none before a
        // detach): a command for one of them, after the detach, is that attachment's late answer.
        std::int64_t ended_first_step = 0, ended_last_step = -1;
        std::string data_channel;  // <prefix>/<robot>/DATA, built once
    };

    // keep_ended_nonces: remember every ended attachment's nonce (with a trial secret, where only a
    // holder of the secret makes attachments, so the sets grow with the trial's own attachments alone).
    explicit RobotLinks(Channels channels, bool keep_ended_nonces = false)
        : channels_(std::move(channels)), keep_ended_nonces_(keep_ended_nonces) {}

    // Robots are added in the world's order (and as they join): index i is the simulation's robot i.
    void add(const std::string& robot);
    std::size_t size() const { return links_.size(); }
    Link& operator[](int i) { return links_[static_cast<std::size_t>(i)]; }
    const Link& operator[](int i) const { return links_[static_cast<std::size_t>(i)]; }

    int index_of(std::string_view robot) const;              // -1: no such robot
    int index_of_command_channel(std::string_view channel) const;  // <prefix>/<robot>/CMD -> robot, else -1

    // A robot attaching (or re-attaching with a new nonce) owes nothing for the
    // round in progress. Returns whether it is a new attachment (not a repeat of the current one's request).
    bool attach(int i, std::int64_t client_nonce, int lane, Clock::time_point now);
    void detach(int i);
    // Whether nonce is one of robot i's attachments that have ended (kept ones only).
    bool has_ended(int i, std::int64_t nonce) const;
    int attached_count() const { return attached_; }

    // A new lock-step round: every attached robot owes a command.
    void begin_round();
    // A command for the round (step) arrived from robot i (attached, not yet answered).
    void answer(int i, std::int64_t step, Clock::time_point now);
    // A command on robot i's channel was refused, for the reason given.
    void refuse(int i, std::string why);
    // Attached robots that have not answered the round.
    int awaiting() const { return awaiting_; }

private:
    struct Hash {
        using is_transparent = void;
        std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
    };
    using Index = std::unordered_map<std::string, int, Hash, std::equal_to<>>;

    void end_attachment(Link& link);

    Channels channels_;
    bool keep_ended_nonces_;
    std::vector<Link> links_;
    Index by_name_;
    Index by_command_channel_;
    int attached_ = 0;
    int awaiting_ = 0;
};

}  // namespace troupe
