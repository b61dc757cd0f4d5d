#include "robot_link.hpp"

#include "channels.hpp"
#include "receive.hpp"

#include <troupe_lcm/attach_reply_t.hpp>
#include <troupe_lcm/attach_request_t.hpp>
#include <troupe_lcm/detach_t.hpp>
#include <troupe_lcm/trial_status_t.hpp>

#include <algorithm>
#include <cstdio>

namespace troupe::client {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kReplyQueue = 4096;
constexpr int kRequestEveryMs = 250;  // an attach request again, until answered
constexpr int kMacRefusalsFor = 4;    // request periods of MAC refusals before a signing robot takes them for its own
// A robot's own copies of one command at most: past them the server's copies of the readings (which it
// answers) cover a loss, and a server that holds a step on purpose (paused, waiting for a robot, a slow one)
// is not sent a copy every --resend-ms for as long as it holds it.
constexpr int kOwnCopies = 3;

}  // namespace

RobotLink::RobotLink(ClientLanes& lanes, LinkOptions options)
    : lanes_(lanes), lcm_(lanes.control()), command_lcm_(&lanes.control()), state_lcm_(&lanes.control()), opt_(std::move(options)),
      client_nonce_(random_nonce()), cmd_channel_(Channels(opt_.channel_prefix).command(opt_.robot)),
      resend_timer_(fresh_timer()) {
    // Every robot of the trial attaches at about the same time, and each reply goes to every
    // process: a deeper queue than LCM's 30 messages, or a reply may be dropped (and asked for again).
    const Channels channels(opt_.channel_prefix);
    lcm_.subscribe(channels.attach_reply(), &RobotLink::on_reply, this)->setQueueCapacity(kReplyQueue);
    // DATA on the base too: a server without lanes answers a lane request with the base URL.
    const std::string data_channel = channels.data(opt_.robot);
    lcm_.subscribe(data_channel, &RobotLink::on_data, this);
    if (lanes_.data()) lanes_.data()->subscribe(data_channel, &RobotLink::on_data, this);
    lcm_.subscribe(channels.detach(), &RobotLink::on_detach, this);
    lcm_.subscribe(channels.status(), &RobotLink::on_status, this);
}

void RobotLink::start_attach() {
    state_ = LinkState::Attaching;
    // A nonce per attachment: with a secret the server takes an ended attachment's nonce never
    // again, so that a recorded request cannot bring a robot back.
    client_nonce_ = random_nonce();
    trial_id_ = 0;
    last_step_ = -1;
    answered_step_ = -1;
    copies_ = 0;
    own_copies_ = 0;
    // A new attachment may be to a server nearer or farther: its waits are measured afresh.
    resend_timer_ = fresh_timer();
    error_.clear();
    mac_refusal_.clear();
    unsigned_replies_ = 0;
    attach_started_ = Clock::now();
    send_request();
}

void RobotLink::send_request() {
    troupe_lcm::attach_request_t req{};
    req.robot = opt_.robot;
    req.client_nonce = client_nonce_;
    req.data_url = lanes_.data_url();
    opt_.secret.sign(req);
    const Channels channels(opt_.channel_prefix);
    if (opt_.bundled && lanes_.data()) lcm_.publish(channels.attach_bundled(), &req);
    else if (lanes_.commands_on_data_lane()) lcm_.publish(channels.attach_commands_on_lane(), &req);
    else lcm_.publish(channels.attach(), &req);
    last_request_ = Clock::now();
}

void RobotLink::tick() {
    const auto now = Clock::now();
    // Given up on MAC refusals a request period before the attach timeout, so that a caller timing the
    // attach itself hears why,
    const auto refused_for_long = std::chrono::milliseconds(std::max(0, opt_.attach_timeout_ms - kRequestEveryMs));
    // and long enough after the first such refusal that several of this robot's own requests were refused
    // too (a robot started long before its server must not take one forged request's refusal for its own).
    const auto refused_since = std::chrono::milliseconds(kMacRefusalsFor * kRequestEveryMs);
    if (state_ == LinkState::Attaching && !mac_refusal_.empty() && now - attach_started_ > refused_for_long &&
        now - first_mac_refusal_ > refused_since) {
        // Nothing but refusals of the MAC for so long: not someone else's unsigned request, but this robot's own.
        state_ = LinkState::Refused;
        error_ = "every attach request was refused for its MAC (" + mac_refusal_ + "); is --secret-file the trial's secret?";
        return;
    }
    if (state_ == LinkState::Attaching && unsigned_replies_ > 0 && now - attach_started_ > refused_for_long &&
        now - first_unsigned_reply_ > refused_since) {
        // Answered, but never with a MAC: a server without a secret (or only a forger) is there.
        state_ = LinkState::Refused;
        error_ = "the server's " + std::to_string(unsigned_replies_) +
                 " attach replies carried no MAC, so none was taken: it runs without a trial secret; is --secret-file "
                 "meant for this server?";
        return;
    }
    if (state_ == LinkState::Attaching && now - last_request_ > std::chrono::milliseconds(kRequestEveryMs)) send_request();
    if (state_ == LinkState::Attached && silent_ms() > opt_.silence_timeout_ms) {
        state_ = LinkState::Detached;
        error_ = "no data from the server for " + std::to_string(opt_.silence_timeout_ms) + " ms";
    }
    if (awaiting_next_step() && own_copies_ < kOwnCopies && now >= resend_due_) {
        // No next step in time: the command may have been lost (or the readings of another robot, or
        // its command: then this copy is a harmless repeat, counted so by the server).
        command_lcm_->publish(cmd_channel_, &cmd_);
        ++commands_resent_;
        ++copies_;
        ++own_copies_;
        resend_due_ = now + resend_timer_.timeout(copies_);
    }
}

RetransmitTimer RobotLink::fresh_timer() const {
    return RetransmitTimer(std::chrono::milliseconds(opt_.resend_ms), std::chrono::microseconds(opt_.resend_min_us));
}

bool RobotLink::awaiting_next_step() const {
    return state_ == LinkState::Attached && lockstep_ && answered_step_ >= 0 && answered_step_ == last_step_;
}

std::chrono::microseconds RobotLink::wake_in() const {
    if (!awaiting_next_step() || own_copies_ >= kOwnCopies) return std::chrono::hours(1);
    return std::max(std::chrono::microseconds(0),
                    std::chrono::duration_cast<std::chrono::microseconds>(resend_due_ - Clock::now()));
}

std::int64_t RobotLink::silent_ms() const {
    return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - last_heard_).count();
}

void RobotLink::on_reply(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    troupe_lcm::attach_reply_t reply{};
    const auto heard = opt_.secret.take_signed(rbuf->data, rbuf->data_size, reply);
    // Every process hears every robot's replies: only this attachment's own are counted.
    if (heard == TrialSecret::Heard::Garbled || reply.robot != opt_.robot || reply.client_nonce != client_nonce_) return;
    if (!drops_.taken(heard)) {
        if (state_ != LinkState::Attaching) return;
        if (heard == TrialSecret::Heard::Unsigned && unsigned_replies_++ == 0) first_unsigned_reply_ = Clock::now();
        // A server with another secret refuses the request for its MAC, and its refusal fails this
        // link's check in turn: not acted on, only what tick() tells when nothing else came.
        if (heard == TrialSecret::Heard::BadMac && !reply.accepted && reply.trial_id == 0) {
            if (mac_refusal_.empty()) first_mac_refusal_ = Clock::now();
            mac_refusal_ = reply.reason;
        }
        return;
    }
    if (state_ != LinkState::Attaching) return;
    if (!reply.accepted && reply.trial_id == 0 && !opt_.secret.empty()) {
        // A refusal naming no trial answers a request whose MAC did not verify. This link signs its
        // requests, so it may answer another process's unsigned one with this nonce: keep asking.
        if (mac_refusal_.empty()) first_mac_refusal_ = Clock::now();
        mac_refusal_ = reply.reason;
        return;
    }
    if (!reply.accepted) {
        state_ = LinkState::Refused;
        error_ = reply.reason;
        return;
    }
    state_ = LinkState::Attached;
    trial_id_ = reply.trial_id;
    lockstep_ = reply.mode == troupe_lcm::attach_reply_t::MODE_LOCKSTEP;
    time_step_s_ = reply.time_step_s;
    first_step_ = reply.step;
    status_step_ = reply.step - 1;  // a STATUS may come of the step before the first DATA
    command_lcm_ = &lanes_.command(reply.command_url);
    state_lcm_ = &lanes_.state(reply.state_url);
    state_wanted_ = reply.state_wanted;
    home_ = {reply.home_x_min_m, reply.home_x_max_m, reply.home_y_min_m, reply.home_y_max_m};
    extra_homes_.clear();
    const std::size_t homes = std::min({static_cast<std::size_t>(std::max(0, reply.homes_count)), reply.homes_x_min_m.size(),
                                        reply.homes_x_max_m.size(), reply.homes_y_min_m.size(), reply.homes_y_max_m.size()});
    for (std::size_t k = 0; k < homes; ++k)
        extra_homes_.push_back({reply.homes_x_min_m[k], reply.homes_x_max_m[k], reply.homes_y_min_m[k], reply.homes_y_max_m[k]});
    last_heard_ = Clock::now();
}

void RobotLink::on_data(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (state_ != LinkState::Attached) return;
    if (!drops_.taken(opt_.secret.take_signed(rbuf->data, rbuf->data_size, incoming_))) return;
    take_data(incoming_);
}

void RobotLink::take_data(troupe_lcm::robot_data_t& msg) {
    if (state_ != LinkState::Attached) return;
    if (msg.header.trial_id != trial_id_ || msg.header.robot != opt_.robot) {
        // Signed by a server with this secret, but for another trial or robot: sent again by someone else.
        if (!opt_.secret.empty()) ++drops_.replayed;
        return;
    }
    // Any DATA of the trial for this robot is the server heard, a step sent again included: under a
    // flood of the command lane the server may send one step many times before the answer gets through.
    const auto now = Clock::now();
    last_heard_ = now;
    if (msg.header.step == answered_step_) {  // our command was lost: say it again
        command_lcm_->publish(cmd_channel_, &cmd_);
        ++copies_;
        resend_due_ = now + resend_timer_.timeout(copies_);
        return;
    }
    // Old, before the attachment, or a repeat of a step still being decided.
    if (msg.header.step <= last_step_ || msg.header.step < first_step_) {
        // Older than readings taken, or of an earlier attachment: with a secret, counted as a replay
        // (or a resend that a newer step overtook).
        if (!opt_.secret.empty() && (msg.header.step < last_step_ || msg.header.step < first_step_)) ++drops_.replayed;
        return;
    }
    // The wait for the next step after the command: a round trip (Karn's rule, retransmit_timer.hpp).
    if (awaiting_next_step()) resend_timer_.round_done(std::chrono::duration_cast<std::chrono::microseconds>(now - sent_at_), copies_);
    std::swap(data_, msg);  // msg's vectors come back with data_'s capacity, for the next decode
    last_step_ = data_.header.step;
    fresh_ = true;
}

void RobotLink::on_detach(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    troupe_lcm::detach_t msg{};
    if (!decode_message(rbuf, msg) || !msg.from_server || msg.header.robot != opt_.robot) return;
    if (!opt_.secret.empty()) {
        // Signed in its own MAC field, and bound to the attachment by its nonce.
        if (msg.mac_size == 0 && msg.mac.empty()) { ++drops_.unsigned_messages; return; }
        if (!opt_.secret.verify(msg)) { ++drops_.bad_mac; return; }
        if (state_ == LinkState::Attached && (msg.header.trial_id != trial_id_ || msg.client_nonce != client_nonce_)) {
            ++drops_.replayed;
            return;
        }
    }
    if (msg.header.trial_id != trial_id_) return;
    if (state_ == LinkState::Attached) {
        state_ = LinkState::Detached;
        error_ = "detached by the server: " + msg.reason;
    }
}

void RobotLink::on_status(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    troupe_lcm::trial_status_t s{};
    if (!drops_.taken(opt_.secret.take_signed(rbuf->data, rbuf->data_size, s))) return;
    if (!opt_.secret.empty() && state_ == LinkState::Attached) {
        // Signed, but of another trial (one secret, several trials) or older than one taken: sent again
        // by someone else. So with a secret a restarted server is noticed by its silence, not its STATUS.
        if (s.header.trial_id != trial_id_ || s.header.step < status_step_) {
            ++drops_.replayed;
            return;
        }
        status_step_ = s.header.step;
    }
    if (state_ == LinkState::Attached && s.header.trial_id != trial_id_) {
        state_ = LinkState::Detached;  // a new trial: the server restarted
        error_ = "the server started a new trial";
        return;
    }
    // The server waiting for other robots (or paused) is not a silent server.
    if (state_ == LinkState::Attached && s.header.trial_id == trial_id_) last_heard_ = Clock::now();
    if (s.header.trial_id == trial_id_ && s.state == troupe_lcm::trial_status_t::FINISHED) {
        state_ = LinkState::Finished;
        error_ = "the trial ended (" + s.end_reason + ")";
    }
}

bool RobotLink::take_readings() {
    const bool f = fresh_ && state_ == LinkState::Attached;
    fresh_ = false;
    return f;
}

std::int8_t wire_action(GripperCommand g) {
    using G = troupe_lcm::gripper_cmd_t;
    switch (g) {
        case GripperCommand::None: return G::NONE;
        case GripperCommand::Open: return G::OPEN;
        case GripperCommand::Close: return G::CLOSE;
        case GripperCommand::Lift: return G::LIFT;
        case GripperCommand::Lower: return G::LOWER;
        case GripperCommand::Stop: return G::STOP;
    }
    return G::NONE;
}

void RobotLink::send(const Command& command, const std::string& behaviour) {
    cmd_.header.trial_id = trial_id_;
    cmd_.header.step = data_.header.step;
    cmd_.header.robot = opt_.robot;
    cmd_.position2d.vx_mps = command.forward_mps;
    cmd_.position2d.va_radps = command.turn_radps;
    cmd_.gripper.action = wire_action(command.gripper);
    cmd_.behaviour = behaviour;
    answered_step_ = cmd_.header.step;
    sent_at_ = Clock::now();
    copies_ = 0;
    own_copies_ = 0;
    resend_due_ = sent_at_ + resend_timer_.timeout();
    opt_.secret.sign(cmd_);
    // Bundled only on the command lane: a server that serves no lanes hears CMD alone.
    if (commands_ && command_lcm_ != &lcm_) commands_->add(*command_lcm_, cmd_);
    else command_lcm_->publish(cmd_channel_, &cmd_);
}

void RobotLink::detach(const std::string& reason) {
    if (state_ != LinkState::Attached) return;
    troupe_lcm::detach_t msg{};
    // The step of the last DATA taken, or the attachment's first when none came yet.
    msg.header = {trial_id_, last_step_ >= first_step_ ? last_step_ : first_step_, opt_.robot};
    msg.from_server = false;
    msg.reason = reason;
    msg.client_nonce = client_nonce_;
    opt_.secret.sign(msg);
    lcm_.publish(Channels(opt_.channel_prefix).detach(), &msg);
    state_ = LinkState::Detached;
}

bool lcm_ok(lcm::LCM& lcm, const std::string& url, const std::string& program) {
    if (lcm.good()) return true;
    std::fprintf(stderr, "%s: cannot open LCM at '%s' (is there a multicast route?)\n", program.c_str(), url.c_str());
    return false;
}

}  // namespace troupe::client
