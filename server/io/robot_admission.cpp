// The vetting order of robot_admission.hpp, check by check; every refusal is
// counted once, under the first check it fails.
#include "robot_admission.hpp"

#include "lcm_codec.hpp"
#include "lcm_lanes.hpp"

#include <troupe_lcm/attach_reply_t.hpp>
#include <troupe_lcm/attach_request_t.hpp>
#include <troupe_lcm/commands_bundle_t.hpp>
#include <troupe_lcm/detach_t.hpp>
#include <troupe_lcm/robot_cmd_t.hpp>

#include <string_view>

namespace troupe {

void RobotAdmission::on_attach(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
    net_.record_received(rbuf, chan);
    troupe_lcm::attach_request_t req{};
    if (!decode_message(rbuf, req)) { ++s_.counters.garbled; return; }
    const Simulation& sim = s_.sim;
    troupe_lcm::attach_reply_t reply{};
    const bool authentic = s_.opt.secret.verify(req);
    reply.robot = req.robot;
    reply.client_nonce = req.client_nonce;
    reply.trial_id = s_.trial_id;
    reply.step = sim.step_index();
    reply.mode = s_.opt.mode == ClockMode::LockStep ? troupe_lcm::attach_reply_t::MODE_LOCKSTEP
                                                    : troupe_lcm::attach_reply_t::MODE_REALTIME;
    reply.time_step_s = sim.world().time_step_s;
    reply.state_wanted = true;
    reply.home_x_min_m = sim.world().home.x_min_m;
    reply.home_x_max_m = sim.world().home.x_max_m;
    reply.home_y_min_m = sim.world().home.y_min_m;
    reply.home_y_max_m = sim.world().home.y_max_m;
    reply.homes_count = static_cast<std::int32_t>(sim.world().homes.size());
    for (const RectDef& h : sim.world().homes) {
        reply.homes_x_min_m.push_back(h.x_min_m);
        reply.homes_x_max_m.push_back(h.x_max_m);
        reply.homes_y_min_m.push_back(h.y_min_m);
        reply.homes_y_max_m.push_back(h.y_max_m);
    }
    RobotLinks& links = s_.links;
    const int i = links.index_of(req.robot);
    if (!authentic) {
        ++s_.counters.bad_mac;
        reply.accepted = false;
        // Naming no trial: a robot that signs its requests then knows the refusal is not for
        // its own (anyone may send an unsigned request with a nonce heard on the wire).
        reply.trial_id = 0;
        reply.reason = "the attach request has no valid MAC: this trial takes robots with its secret only (--secret-file)";
    } else if (i < 0) {
        ++s_.counters.unknown_robot;
        reply.accepted = false;
        reply.reason = "no robot named '" + req.robot + "' in world " + sim.world().name;
    } else if (s_.trial.finished()) {
        reply.accepted = false;
        reply.reason = "the trial is over";
    } else if (!s_.opt.secret.empty() && links.has_ended(i, req.client_nonce)) {
        // A signed request of an attachment that has ended, sent again: one attachment per nonce,
        // so a recorded request neither takes the robot back nor revives a robot whose process is gone.
        ++s_.counters.replayed;
        reply.accepted = false;
        reply.reason = "this nonce's attachment has ended (detached, or replaced by a newer one): each attachment takes a fresh nonce";
    } else {
        const bool was_attached = links[i].attached;
        std::string refusal;
        const int lane = net_.open_data_lane(req.data_url, s_.counters, refusal);
        // A robot attaching mid-step owes nothing for this step; it
        // takes part from the next published step on.
        if (links.attach(i, req.client_nonce, lane, ServerState::Clock::now())) {
            ++s_.counters.attaches;
            // The step of the first DATA this attachment gets; none of an earlier step follows.
            // A repeat of the request (its reply lost) is answered with the same step.
            links[i].first_step = sim.step_index() + (s_.round_open && links[i].answered ? 1 : 0);
            // Bundles (and commands heard on the data lane) only on a data lane, and only as the
            // attachment asked at its start: a repeat of the request on another channel changes nothing.
            links[i].bundled = lane >= 0 && chan == s_.channels.attach_bundled();
            links[i].commands_on_lane = lane >= 0 && chan == s_.channels.attach_commands_on_lane() && net_.hear_commands_on(lane, refusal);
            s_.log("robot " + req.robot + (was_attached ? " re-attached" : " attached") + " at step " +
                   std::to_string(links[i].first_step) + (lane >= 0 ? " on data lane " + std::to_string(lane) : "") +
                   (refusal.empty() ? "" : " (" + refusal + ")"));
        }
        if (lane < 0) links[i].commands_on_lane = false;
        if (lane >= 0) {
            reply.data_url = data_lane_url(s_.opt.lcm_url, lane);
            reply.command_url = links[i].commands_on_lane ? reply.data_url : net_.command_url();
            reply.state_url = net_.state_url();
            reply.state_wanted = net_.state_lane() != nullptr;
        }
        // Attached all the same: the reason says what was not given as asked (a lane, commands heard on it).
        reply.reason = refusal;
        reply.accepted = true;
        reply.step = links[i].first_step;
    }
    net_.publish(s_.channels.attach_reply(), reply);
}

void RobotAdmission::on_command(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
    const bool bare = net_.records_verified_commands_bare();  // then recorded once its MAC is checked
    if (!bare) net_.record_received(rbuf, chan);
    RobotLinks& links = s_.links;
    ServerCounters& counters = s_.counters;
    // The channel names the robot; what is refused on it is noted there, so that a robot
    // detached at its deadline is told why its commands did not count.
    const int i = links.index_of_command_channel(chan);
    troupe_lcm::robot_cmd_t cmd{};
    if (!decode_message(rbuf, cmd)) {
        if (bare) net_.record_received(rbuf, chan + "_REFUSED");
        ++counters.garbled;
        links.refuse(i, "it did not decode as robot_cmd_t");
        return;
    }
    take_command(i, cmd, rbuf, chan);
}

void RobotAdmission::on_command_bundle(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
    troupe_lcm::commands_bundle_t bundle{};
    if (!decode_message(rbuf, bundle)) {
        net_.record_received(rbuf, chan);
        ++s_.counters.garbled;
        return;
    }
    const bool copied = net_.recording() || net_.mirror();
    bool recorded_whole = false;  // the bundle as it came, once, when it names no robot of the trial
    const auto count = static_cast<std::size_t>(bundle.commands_count);
    for (std::size_t k = 0; k < count && k < bundle.commands.size(); ++k) {
        const troupe_lcm::robot_cmd_t& cmd = bundle.commands[k];
        // The recording holds each command as its robot's own CMD, as without bundles; a name
        // that is no robot's is not made into a channel (it could be any length): it is
        // recorded inside the bundle as it came.
        const int i = s_.links.index_of(cmd.header.robot);
        if (i < 0) {
            if (copied && !recorded_whole) net_.record_received(rbuf, chan);
            recorded_whole = true;
            take_command(i, cmd, nullptr, std::string());  // counted; not mirrored under a made-up name
            continue;
        }
        const std::string own = copied ? s_.channels.command(cmd.header.robot) : std::string();
        take_command(i, cmd, nullptr, own);  // recorded there, once its MAC is checked
    }
}

void RobotAdmission::take_command(int i, const troupe_lcm::robot_cmd_t& cmd, const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
    RobotLinks& links = s_.links;
    ServerCounters& counters = s_.counters;
    const bool verified = s_.opt.secret.verify(cmd);
    net_.record_command(rbuf, chan, cmd, verified);
    if (!verified) {
        ++counters.bad_mac;
        links.refuse(i, "its MAC did not verify with the trial's secret");
        return;
    }
    if (cmd.header.trial_id != s_.trial_id) {
        ++counters.foreign_trial;
        links.refuse(i, "it named trial " + std::to_string(cmd.header.trial_id) + ", not " + std::to_string(s_.trial_id));
        return;
    }
    if (rbuf) net_.mirror_received(rbuf, chan);
    else if (net_.mirror() && !chan.empty()) net_.mirror_sent(chan, cmd);
    if (i < 0) { ++counters.unknown_robot; return; }
    if (cmd.header.robot != s_.robot_name(i)) {
        ++counters.unknown_robot;
        links.refuse(i, "its header named robot '" + cmd.header.robot + "'");
        return;
    }
    const RobotLinks::Link& link = links[i];
    if (!link.attached) {
        // A late answer of the attachment the server ended (a stall past the deadline, then the
        // robot answers the readings resent to it): no intruder, and no error of the robot's.
        if (cmd.header.step >= link.ended_first_step && cmd.header.step <= link.ended_last_step) ++counters.after_detach;
        else ++counters.not_attached;
        return;
    }
    const std::int64_t step = s_.sim.step_index();
    if (s_.opt.mode == ClockMode::RealTime && !s_.opt.secret.empty() &&
        (cmd.header.step <= link.answered_step || cmd.header.step < link.first_step)) {
        // In real time any step goes, but with a secret not one already taken or from before the attachment: a replay.
        ++counters.replayed;
        return;
    }
    if (s_.opt.mode == ClockMode::LockStep) {
        // A repeat of an answer already taken (its DATA was sent again and crossed the answer): no error.
        if (cmd.header.step == link.answered_step) { ++counters.repeated; return; }
        if (cmd.header.step != step || link.answered) {
            ++counters.stale_step;
            links.refuse(i, "it was for step " + std::to_string(cmd.header.step) + " while the server was at step " +
                                std::to_string(step));
            return;
        }
    }
    if (s_.trial.set_command(i, decode_command(cmd), behaviour_name(cmd.behaviour))) ++counters.clamped;
    links.answer(i, cmd.header.step, ServerState::Clock::now());
}

void RobotAdmission::on_detach(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
    net_.record_received(rbuf, chan);
    ServerCounters& counters = s_.counters;
    troupe_lcm::detach_t msg{};
    if (!decode_message(rbuf, msg)) { ++counters.garbled; return; }
    if (msg.from_server) return;  // our own
    if (!s_.opt.secret.verify(msg)) { ++counters.bad_mac; return; }
    if (msg.header.trial_id != s_.trial_id) { ++counters.foreign_trial; return; }
    const int i = s_.links.index_of(msg.header.robot);
    if (i < 0) { ++counters.unknown_robot; return; }
    if (!s_.links[i].attached) return;
    // A robot's detach of another (earlier) attachment, sent again, must not end this one.
    if (!s_.opt.secret.empty() && msg.client_nonce != s_.links[i].client_nonce) { ++counters.replayed; return; }
    ++counters.detaches_requested;
    detach(i, "robot asked: " + msg.reason, false);
}

void RobotAdmission::detach(int i, const std::string& reason, bool tell_robot) {
    if (s_.links[i].attached) {
        s_.links[i].ended_first_step = s_.links[i].first_step;
        s_.links[i].ended_last_step = s_.sim.step_index();
    }
    s_.links.detach(i);
    s_.trial.note_detach(i, reason);
    const std::string& name = s_.robot_name(i);
    s_.log("robot " + name + " detached at step " + std::to_string(s_.sim.step_index()) + ": " + reason);
    if (!tell_robot) return;
    troupe_lcm::detach_t msg{};
    msg.header = {s_.trial_id, s_.sim.step_index(), name};
    msg.from_server = true;
    msg.reason = reason;
    msg.client_nonce = s_.links[i].client_nonce;
    // Signed (with a secret) in its own MAC field: the nonce binds it to the attachment it ends.
    s_.opt.secret.sign(msg);
    net_.publish(s_.channels.detach(), msg);
}

}  // namespace troupe
