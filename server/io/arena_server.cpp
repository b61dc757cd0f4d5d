#include "arena_server.hpp"

#include "atomic_file.hpp"
#include "event_log.hpp"
#include "exit_status.hpp"
#include "lane_receiver.hpp"
#include "lcm_codec.hpp"
#include "lcm_lanes.hpp"
#include "plain_name.hpp"
#include "receive.hpp"
#include "robot_links.hpp"
#include "server_counters.hpp"

#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/attach_reply_t.hpp>
#include <troupe_lcm/attach_request_t.hpp>
#include <troupe_lcm/detach_t.hpp>
#include <troupe_lcm/supervisor_cmd_t.hpp>
#include <troupe_lcm/trial_status_t.hpp>


#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <string>
#include <stdexcept>
#include <thread>
#include <unordered_map>
#include <vector>

namespace troupe {

namespace {

using Clock = std::chrono::steady_clock;

// A behaviour name as the record keeps it: a robot may send anything, but the
// record holds short plain names (at most 32 of letters, digits, '_', '-').
std::string_view behaviour_name(const std::string& name) {
    return name.size() <= 32 && is_plain_name(name) ? std::string_view(name) : "(unnamed)";
}

int ms_until(Clock::time_point t) {
    const auto us = std::chrono::duration_cast<std::chrono::microseconds>(t - Clock::now()).count();
    return us <= 0 ? 0 : static_cast<int>((us + 999) / 1000);
}

}  // namespace

struct ArenaServer::Impl {
    Trial trial;
    Simulation& sim;
    ServerOptions opt;
    lcm::LCM lcm;
    std::int64_t trial_id = random_nonce();
    RobotLinks links;
    // Lanes (lcm_lanes.hpp): robots' CMD comes in on the command lane, their STATE on the
    // state lane (heard only when recorded or mirrored); each robot process's DATA goes
    // out on its own data lane, opened when it first asks.
    std::string command_url;                       // "" = no lanes (the base URL is not udpm, or --no-lanes)
    std::string state_url;
    // The lanes the server hears are read in its own thread (lane_receiver.hpp): no hand-off per datagram.
    std::unique_ptr<LaneReceiver> command_lane;
    std::unique_ptr<LaneReceiver> state_lane;      // only when STATE is recorded or mirrored: nobody else need wake for it
    std::vector<std::unique_ptr<lcm::LCM>> data_lanes;
    ServerCounters counters;
    // With a trial secret: the highest supervisor message number taken from each sender (against replays).
    std::unordered_map<std::int64_t, std::int64_t> supervisor_sequence;
    bool paused = false;
    // Whether the current step's DATA has gone out (and its commands are awaited): a robot
    // attaching then gets its first DATA at the next step.
    bool round_open = false;
    std::int64_t step_budget = 0;  // steps to take while paused
    troupe_lcm::robot_data_t data_msg{};
    troupe_lcm::world_snapshot_t snapshot_msg{};
    std::unique_ptr<EventLogWriter> recording;
    std::unique_ptr<lcm::LCM> monitor;  // --monitor-url: observers' own LCM, out of the trial's traffic
    SnapshotEncoder snapshots;
    std::vector<std::uint8_t> attached_flags;
    std::int64_t last_snapshot_step = -1;
    Clock::time_point next_snapshot_at{};
    Clock::time_point paced_from{};  // lock-step with a pace: when the current run of paced steps began
    std::int64_t paced_steps = 0;
    // The geometry is also repeated now and then, for a viewer or a log that joins late.
    static constexpr std::int64_t kGeometryEverySteps = 1000;
    // A lock-step round this long says RUNNING on STATUS (and again as often), so that robots waiting for
    // the next step do not take the server for gone (their silence rule: 2 s in troupe-robot).
    static constexpr auto kLongRound = std::chrono::milliseconds(500);
    static constexpr auto kDrainBudget = std::chrono::milliseconds(20);
    Clock::time_point started = Clock::now();
    Clock::time_point stepping_started = Clock::now();  // after the wait for robots

    Impl(const WorldDef& world, ServerOptions o)
        : trial(world, o.seed), sim(trial.sim()), opt(std::move(o)), lcm(url_to_listen_on(opt.lcm_url)), links(opt.channel_prefix, !opt.secret.empty()) {
        if (!opt.record_path.empty()) recording = std::make_unique<EventLogWriter>(opt.record_path);
        if (!opt.monitor_url.empty()) {
            monitor = std::make_unique<lcm::LCM>(opt.monitor_url);
            if (!monitor->good()) throw std::runtime_error("cannot open the monitor LCM at '" + opt.monitor_url + "'");
        }
        for (const RobotDef& r : world.robots) links.add(r.name);
        if (opt.lanes) {
            command_url = command_lane_url(opt.lcm_url);
            if (!command_url.empty()) {
                command_lane = std::make_unique<LaneReceiver>(with_receive_buffer(command_url, kLaneReceiveBufferBytes));
                if (!command_lane->good()) throw std::runtime_error("cannot open the command lane: " + command_lane->error());
                state_url = state_lane_url(opt.lcm_url);
                if (recording || mirror()) {
                    state_lane = std::make_unique<LaneReceiver>(with_receive_buffer(state_url, kLaneReceiveBufferBytes));
                    if (!state_lane->good()) throw std::runtime_error("cannot open the state lane: " + state_lane->error());
                }
            }
            data_lanes.resize(kMaxDataLanes);
        }
    }

    // The LCM that carries robot i's DATA.
    lcm::LCM& data_lcm(int i) {
        const int lane = links[i].lane;
        return lane < 0 ? lcm : *data_lanes[static_cast<std::size_t>(lane)];
    }

    // The data lane a robot asked for, opened on first use; -1 (the base URL) when the
    // server has no lanes or the URL is not one of this trial's data lanes.
    int open_data_lane(const std::string& url) {
        if (url.empty() || !command_lane) return -1;
        const int lane = data_lane_of(opt.lcm_url, url);
        if (lane < 0) {
            ++counters.refused_lanes;
            return -1;
        }
        auto& slot = data_lanes[static_cast<std::size_t>(lane)];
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

    std::string channel(const char* name) const { return opt.channel_prefix + "/" + name; }

    // Every message the server sends goes out here (on the trial's URL, or via a lane), and into the recording when there is one.
    template <class Msg>
    void publish(const std::string& chan, const Msg& msg, lcm::LCM* via = nullptr) {
        (via ? *via : lcm).publish(chan, &msg);
        if (recording) recording->write(chan, msg, EventLogWriter::now_us());
    }
    // What observers need (geometry, snapshots, status) goes to the monitor too.
    template <class Msg>
    void publish_for_observers(const std::string& chan, const Msg& msg) {
        publish(chan, msg);
        if (monitor) monitor->publish(chan, &msg);
    }
    void record_received(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
        if (recording) recording->write_raw(chan, rbuf->data, rbuf->data_size, rbuf->recv_utime);
    }
    // --monitor-lanes: the robots' own traffic (DATA, CMD, STATE) is copied to the monitor, so that
    // lcm-spy or lcm-logger there sees the whole trial, whatever lane each part travelled on.
    bool mirror() const { return monitor && opt.monitor_lanes; }
    void mirror_received(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
        if (mirror()) monitor->publish(chan, rbuf->data, rbuf->data_size);
    }
    void on_state(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
        record_received(rbuf, chan);
        mirror_received(rbuf, chan);
    }
    int attached_count() const { return links.attached_count(); }
    void log(const std::string& text) const {
        if (!opt.quiet) std::fprintf(stderr, "troupe-server: %s\n", text.c_str());
    }

    // LCM queues at most 30 messages per subscription before it drops; a round's
    // commands (and an attach burst) come all at once, so their queues hold a team's worth.
    std::vector<lcm::Subscription*> team_queues;
    int team_queue_capacity() const { return 4 * static_cast<int>(links.size()) + 64; }
    void deepen(lcm::Subscription* s) {
        if (!s) return;
        s->setQueueCapacity(team_queue_capacity());
        team_queues.push_back(s);
    }
    void team_grew() {
        for (lcm::Subscription* s : team_queues) s->setQueueCapacity(team_queue_capacity());
    }

    void subscribe() {
        deepen(lcm.subscribe(channel("ATTACH"), &Impl::on_attach, this));
        deepen(lcm.subscribe(opt.channel_prefix + "/[^/]+/CMD", &Impl::on_command, this));
        lcm.subscribe(channel("DETACH"), &Impl::on_detach, this);
        lcm.subscribe(channel("SUPERVISOR"), &Impl::on_supervisor, this);
        // The robots' STATE is only for watching: the server hears it when it records or mirrors.
        const bool hear_state = recording || mirror();
        if (hear_state) deepen(lcm.subscribe(opt.channel_prefix + "/[^/]+/STATE", &Impl::on_state, this));
        // The lanes queue in the kernel's socket buffer (kLaneReceiveBufferBytes), not in LCM's 30-message queues.
        if (command_lane) command_lane->subscribe(opt.channel_prefix + "/[^/]+/CMD", &Impl::on_command, this);
        if (state_lane) state_lane->subscribe(opt.channel_prefix + "/[^/]+/STATE", &Impl::on_state, this);
        if (monitor) monitor->subscribe(channel("SUPERVISOR"), &Impl::on_supervisor, this);
    }

    // ---- incoming ----------------------------------------------------------

    void on_attach(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
        record_received(rbuf, chan);
        troupe_lcm::attach_request_t req{};
        if (!decode_message(rbuf, req)) { ++counters.garbled; return; }
        troupe_lcm::attach_reply_t reply{};
        const bool authentic = opt.secret.verify(req);
        reply.robot = req.robot;
        reply.client_nonce = req.client_nonce;
        reply.trial_id = trial_id;
        reply.step = sim.step_index();
        reply.mode = opt.mode == ClockMode::LockStep ? troupe_lcm::attach_reply_t::MODE_LOCKSTEP
                                                     : troupe_lcm::attach_reply_t::MODE_REALTIME;
        reply.time_step_s = sim.world().time_step_s;
        reply.state_wanted = true;
        reply.home_x_min_m = sim.world().home.x_min_m;
        reply.home_x_max_m = sim.world().home.x_max_m;
        reply.home_y_min_m = sim.world().home.y_min_m;
        reply.home_y_max_m = sim.world().home.y_max_m;
        const int i = links.index_of(req.robot);
        if (!authentic) {
            ++counters.bad_mac;
            reply.accepted = false;
            // Naming no trial: a robot that signs its requests then knows the refusal is not for
            // its own (anyone may send an unsigned request with a nonce heard on the wire).
            reply.trial_id = 0;
            reply.reason = "the attach request has no valid MAC: this trial takes robots with its secret only (--secret-file)";
        } else if (i < 0) {
            ++counters.unknown_robot;
            reply.accepted = false;
            reply.reason = "no robot named '" + req.robot + "' in world " + sim.world().name;
        } else if (trial.finished()) {
            reply.accepted = false;
            reply.reason = "the trial is over";
        } else if (!opt.secret.empty() && links.has_ended(i, req.client_nonce)) {
            // A signed request of an attachment that has ended, sent again: one attachment per nonce,
            // so a recorded request neither takes the robot back nor revives a robot whose process is gone.
            ++counters.replayed;
            reply.accepted = false;
            reply.reason = "this nonce's attachment has ended (detached, or replaced by a newer one): each attachment takes a fresh nonce";
        } else {
            const bool was_attached = links[i].attached;
            const int lane = open_data_lane(req.data_url);
            // A robot attaching mid-step owes nothing for this step; it
            // takes part from the next published step on.
            if (links.attach(i, req.client_nonce, lane, Clock::now())) {
                ++counters.attaches;
                log("robot " + req.robot + (was_attached ? " re-attached" : " attached") + " at step " +
                    std::to_string(sim.step_index()) + (lane >= 0 ? " on data lane " + std::to_string(lane) : ""));
                // The step of the first DATA this attachment gets; none of an earlier step follows.
                // A repeat of the request (its reply lost) is answered with the same step.
                links[i].first_step = sim.step_index() + (round_open && links[i].answered ? 1 : 0);
            }
            if (lane >= 0) {
                reply.data_url = req.data_url;
                reply.command_url = command_url;
                reply.state_url = state_url;
                reply.state_wanted = state_lane != nullptr;
            }
            reply.accepted = true;
            reply.step = links[i].first_step;
        }
        publish(channel("ATTACH_REPLY"), reply);
    }

    void on_command(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
        record_received(rbuf, chan);
        // The channel names the robot; what is refused on it is noted there, so that a robot
        // detached at its deadline is told why its commands did not count.
        const int i = links.index_of_command_channel(chan);
        troupe_lcm::robot_cmd_t cmd{};
        if (!decode_message(rbuf, cmd)) {
            ++counters.garbled;
            links.refuse(i, "it did not decode as robot_cmd_t");
            return;
        }
        if (!opt.secret.verify(cmd)) {
            ++counters.bad_mac;
            links.refuse(i, "its MAC did not verify with the trial's secret");
            return;
        }
        if (cmd.header.trial_id != trial_id) {
            ++counters.foreign_trial;
            links.refuse(i, "it named trial " + std::to_string(cmd.header.trial_id) + ", not " + std::to_string(trial_id));
            return;
        }
        mirror_received(rbuf, chan);
        if (i < 0) { ++counters.unknown_robot; return; }
        if (cmd.header.robot != sim.world().robots[static_cast<std::size_t>(i)].name) {
            ++counters.unknown_robot;
            links.refuse(i, "its header named robot '" + cmd.header.robot + "'");
            return;
        }
        const RobotLinks::Link& link = links[i];
        if (!link.attached) { ++counters.not_attached; return; }
        if (opt.mode == ClockMode::RealTime && !opt.secret.empty() &&
            (cmd.header.step <= link.answered_step || cmd.header.step < link.first_step)) {
            // In real time any step goes, but with a secret not one already taken or from before the attachment: a replay.
            ++counters.replayed;
            return;
        }
        if (opt.mode == ClockMode::LockStep) {
            // A repeat of an answer already taken (its DATA was sent again and crossed the answer): no error.
            if (cmd.header.step == link.answered_step) { ++counters.repeated; return; }
            if (cmd.header.step != sim.step_index() || link.answered) {
                ++counters.stale_step;
                links.refuse(i, "it was for step " + std::to_string(cmd.header.step) + " while the server was at step " +
                                    std::to_string(sim.step_index()));
                return;
            }
        }
        if (trial.set_command(i, decode_command(cmd), behaviour_name(cmd.behaviour))) ++counters.clamped;
        links.answer(i, cmd.header.step, Clock::now());
    }

    void on_detach(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
        record_received(rbuf, chan);
        troupe_lcm::detach_t msg{};
        if (!decode_message(rbuf, msg)) { ++counters.garbled; return; }
        if (msg.from_server) return;  // our own
        if (!opt.secret.verify(msg)) { ++counters.bad_mac; return; }
        if (msg.header.trial_id != trial_id) { ++counters.foreign_trial; return; }
        const int i = links.index_of(msg.header.robot);
        if (i < 0) { ++counters.unknown_robot; return; }
        if (!links[i].attached) return;
        // A robot's detach of another (earlier) attachment, sent again, must not end this one.
        if (!opt.secret.empty() && msg.client_nonce != links[i].client_nonce) { ++counters.replayed; return; }
        ++counters.detaches_requested;
        detach(i, "robot asked: " + msg.reason, false);
    }

    void on_supervisor(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
        record_received(rbuf, chan);
        troupe_lcm::supervisor_cmd_t cmd{};
        if (!decode_message(rbuf, cmd)) { ++counters.garbled; return; }
        using S = troupe_lcm::supervisor_cmd_t;
        // Asking for the geometry changes nothing: a viewer may ask before it knows the trial id.
        if (cmd.action == S::SEND_GEOMETRY && cmd.trial_id == 0) { publish_geometry(); return; }
        if (!opt.secret.verify(cmd)) { ++counters.bad_mac; return; }
        if (cmd.trial_id != trial_id) { ++counters.foreign_trial; return; }
        if (!opt.secret.empty()) {
            // Each sender numbers its messages upwards: one heard before (a replay) is refused.
            auto [it, fresh] = supervisor_sequence.try_emplace(cmd.sender, cmd.sequence);
            if (!fresh && cmd.sequence <= it->second) { ++counters.replayed; return; }
            it->second = cmd.sequence;
        }
        switch (cmd.action) {
            case S::PAUSE: paused = true; step_budget = 0; break;
            case S::RESUME: paused = false; break;
            case S::STEP: step_budget += std::max(0, cmd.steps); break;
            case S::END_TRIAL: trial.end(TrialEnd::Supervisor); break;
            case S::SET_POSE: set_pose(cmd); break;
            case S::SEND_GEOMETRY: publish_geometry(); return;
            case S::EVENT: schedule_event(cmd.event); break;
            default: ++counters.garbled; return;
        }
        publish_status();
    }

    void schedule_event(const troupe_lcm::world_event_t& wire) {
        WorldEvent e;
        std::string why;
        if (!decode_event(wire, e, why)) {
            ++counters.refused_events;
            log("supervisor EVENT refused: " + why);
            return;
        }
        trial.schedule(std::move(e));
    }

    void set_pose(const troupe_lcm::supervisor_cmd_t& cmd) {
        const Pose2 pose{cmd.x_m, cmd.y_m, cmd.yaw_rad};
        bool ok = false;
        if (cmd.object.rfind("puck:", 0) == 0) {
            try {
                ok = sim.set_puck_pose(std::stoi(cmd.object.substr(5)), pose);
            } catch (...) {
                ok = false;
            }
        } else {
            ok = sim.set_robot_pose(sim.robot_index(cmd.object), pose);
        }
        if (!ok) {
            ++counters.refused_set_pose;
            log("supervisor SET_POSE refused for '" + cmd.object + "' (no such object, home, or outside the arena)");
        }
    }

    // ---- outgoing ----------------------------------------------------------

    void detach(int i, const std::string& reason, bool tell_robot) {
        links.detach(i);
        trial.note_detach(i, reason);
        const std::string& name = sim.world().robots[static_cast<std::size_t>(i)].name;
        log("robot " + name + " detached at step " + std::to_string(sim.step_index()) + ": " + reason);
        if (!tell_robot) return;
        troupe_lcm::detach_t msg{};
        msg.header = {trial_id, sim.step_index(), name};
        msg.from_server = true;
        msg.reason = reason;
        msg.client_nonce = links[i].client_nonce;
        publish(channel("DETACH"), msg);
    }

    void publish_data(int i) {
        data_msg.header.trial_id = trial_id;
        data_msg.header.step = sim.step_index();
        data_msg.header.robot = sim.world().robots[static_cast<std::size_t>(i)].name;
        data_msg.sim_time_s = sim.sim_time_s();
        encode_readings(sim.readings(i), data_msg);
        const std::string& chan = links[i].data_channel;
        publish(chan, data_msg, &data_lcm(i));  // on its data lane, when it has one
        if (mirror()) monitor->publish(chan, &data_msg);
    }


    void publish_status(std::int8_t state_override = -1, const std::string& end_reason = "") {
        using T = troupe_lcm::trial_status_t;
        T s;
        encode_status(trial, state_override >= 0 ? state_override : paused ? T::PAUSED : T::RUNNING, attached_count(),
                      end_reason, s);
        s.header.trial_id = trial_id;
        const ServerCounters c = reported_counters();
        s.rejected_messages = c.rejected();
        s.clamped_commands = c.clamped;
        publish_for_observers(channel("STATUS"), s);
    }

    void encode_snapshot() {
        snapshot_msg.header = {trial_id, sim.step_index(), ""};
        attached_flags.resize(links.size());
        for (std::size_t i = 0; i < links.size(); ++i) attached_flags[i] = links[static_cast<int>(i)].attached ? 1 : 0;
        snapshots.encode(trial, attached_flags, snapshot_msg);
    }

    // A recording has a snapshot of every step, whatever goes out on the network
    // (a snapshot per step there would cost every process of the trial a datagram more).
    void record_snapshot() {
        if (!recording || last_snapshot_step == sim.step_index()) return;
        encode_snapshot();
        recording->write(channel("WORLD"), snapshot_msg, EventLogWriter::now_us());
        last_snapshot_step = sim.step_index();
    }

    void publish_snapshot() {
        encode_snapshot();
        publish_for_observers(channel("WORLD"), snapshot_msg);
        last_snapshot_step = sim.step_index();
        if (opt.snapshot_hz > 0.0)
            next_snapshot_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / opt.snapshot_hz));
    }

    void publish_geometry() {
        troupe_lcm::world_geometry_t g{};
        encode_geometry(sim.world(), g);
        g.header = {trial_id, sim.step_index(), ""};
        publish_for_observers(channel("GEOMETRY"), g);
    }

    void after_step() {
        const std::int64_t k = sim.step_index();
        if (k % kGeometryEverySteps == 0) publish_geometry();
        if (opt.status_every > 0 && k % opt.status_every == 0) publish_status();
        if (opt.snapshot_every > 0 && k % opt.snapshot_every == 0) publish_snapshot();
        else if (opt.snapshot_hz > 0.0 && Clock::now() >= next_snapshot_at) publish_snapshot();
        record_snapshot();
    }

    // ---- loops -------------------------------------------------------------

    // Waits up to timeout_ms for traffic on the trial's LCM, its lanes and the monitor's (those
    // there are) and handles what came; returns how many messages were handled.
    int handle(int timeout_ms) { return handle_any({&lcm, monitor.get()}, {command_lane.get(), state_lane.get()}, timeout_ms); }
    // The counters as reported: datagrams on the lanes that are not whole LCM messages count as
    // garbled (LCM drops them unseen on the base URL).
    ServerCounters reported_counters() const {
        ServerCounters c = counters;
        for (const LaneReceiver* lane : {command_lane.get(), state_lane.get()})
            if (lane) c.garbled += lane->counters().not_lcm + lane->counters().fragments;
        c.dropped = command_lane_drops();
        return c;
    }

    std::int64_t command_lane_drops() const { return command_lane ? command_lane->counters().dropped : 0; }

    // What is waiting now, for a bounded time: under a flood something is always waiting, and a
    // drain to the end would keep the server from its robots for as long as the flood lasts.
    void drain() {
        const auto until = Clock::now() + kDrainBudget;
        while (handle(0) > 0 && Clock::now() < until) {}
    }

    // Returns false when stopped while paused.
    bool wait_while_paused(const std::atomic<bool>& stop) {
        auto next_status = Clock::now();
        while (paused && step_budget == 0 && !stop && !trial.finished()) {
            if (Clock::now() >= next_status) {
                publish_status();
                next_status = Clock::now() + std::chrono::milliseconds(500);
            }
            handle(50);
        }
        return !stop && !trial.finished();
    }

    // Handles traffic, saying WAITING on STATUS, until arrived() or --start-wait-ms is over; returns arrived().
    template <class Arrived>
    bool wait_until(const std::atomic<bool>& stop, Arrived arrived) {
        const auto give_up = Clock::now() + std::chrono::milliseconds(opt.start_wait_ms);
        auto next_status = Clock::now();
        while (!stop && !trial.finished() && !arrived() && Clock::now() < give_up) {
            if (Clock::now() >= next_status) {
                publish_status(troupe_lcm::trial_status_t::WAITING);
                next_status = Clock::now() + std::chrono::milliseconds(200);
            }
            handle(std::max(1, std::min(50, ms_until(give_up))));
        }
        return arrived();
    }

    void wait_for_robots(const std::atomic<bool>& stop) {
        // With none attached the trial does not start (keep_team ends it and says so).
        if (!wait_until(stop, [&] { return attached_count() >= sim.robot_count(); }) && attached_count() > 0)
            log("starting with " + std::to_string(attached_count()) + " of " + std::to_string(sim.robot_count()) +
                " robots attached; the rest may attach late");
    }

    // Waits (as at the start) for one robot that joined, or that recovers from a kill, to attach:
    // in lock-step it takes part from the step it entered at, so the trial stays the same.
    void wait_for_robot(int i, const std::atomic<bool>& stop) {
        if (!wait_until(stop, [&] { return links[i].attached; }))
            log("robot " + sim.world().robots[static_cast<std::size_t>(i)].name + " did not attach within " +
                std::to_string(opt.start_wait_ms) + " ms; going on without it (it may attach late)");
    }

    // No robot attached, and one missing that no scripted kill took away (it never came, missed a
    // deadline, or left): stepping would simulate an empty world, in lock-step at full speed to the
    // time limit. A robot killed by an event is the trial's own design (it may be started again).
    bool team_gone() const {
        if (attached_count() > 0) return false;
        for (int i = 0; i < static_cast<int>(links.size()); ++i)
            if (!links[i].killed) return true;
        return false;
    }

    // Whether the trial has robots to go on with: when the team is gone the server waits for one to
    // attach (wait: up to --start-wait-ms, as at the start; not again right after the start's own
    // wait), and when none comes the trial ends as NoRobots, never simulated on to its time limit.
    bool keep_team(const std::atomic<bool>& stop, bool wait) {
        if (!team_gone()) return true;
        if (wait) {
            log("no robot attached at step " + std::to_string(sim.step_index()) + "; waiting up to " +
                std::to_string(opt.start_wait_ms) + " ms for one to attach");
            if (wait_until(stop, [&] { return attached_count() > 0; })) return true;
        }
        if (stop || trial.finished()) return false;
        log("no robot attached at step " + std::to_string(sim.step_index()) + ": the trial ends");
        trial.end(TrialEnd::NoRobots);
        return false;
    }

    // The world events applied at the start of the current step: each announced on
    // P/EVENT, and what needs a robot's process done (the process itself is its
    // launcher's: troupe-run starts and kills it when it hears the event).
    void act_on_events(const std::atomic<bool>& stop) {
        for (const AppliedEvent& a : trial.events_applied_now()) {
            troupe_lcm::world_event_t msg{};
            encode_event(a, trial_id, msg);
            publish_for_observers(channel("EVENT"), msg);
            log(std::string(name_of(a.event.kind)) + " at step " + std::to_string(a.step) + ": " + a.outcome);
            if (!a.applied) continue;
            if (a.event.kind == EventKind::RobotJoin) {
                while (static_cast<int>(links.size()) < sim.robot_count())
                    links.add(sim.world().robots[links.size()].name);
                team_grew();
                if (opt.mode == ClockMode::LockStep) wait_for_robot(a.robot, stop);
            } else if (a.event.kind == EventKind::RobotFail && a.event.mode == FailMode::Kill) {
                links[a.robot].killed = true;
                if (links[a.robot].attached)
                    detach(a.robot, "robot_fail (kill) at step " + std::to_string(a.step), true);
            } else if (a.event.kind == EventKind::RobotRecover && a.event.mode == FailMode::Kill) {
                links[a.robot].killed = false;
                if (opt.mode == ClockMode::LockStep) wait_for_robot(a.robot, stop);
            }
        }
    }

    void run_lockstep(const std::atomic<bool>& stop) {
        wait_for_robots(stop);
        trial.start();
        act_on_events(stop);
        stepping_started = Clock::now();
        if (opt.snapshot_every > 0 || opt.snapshot_hz > 0.0) publish_snapshot();
        record_snapshot();
        if (!keep_team(stop, false)) return;
        while (!stop && !trial.finished()) {
            if (!wait_while_paused(stop)) break;
            drain();  // late attaches, supervisor commands
            if (!keep_team(stop, true)) break;
            links.begin_round();
            const int team = static_cast<int>(links.size());
            for (int i = 0; i < team; ++i)
                if (links[i].attached) publish_data(i);
            round_open = true;
            auto deadline = Clock::now() + std::chrono::milliseconds(opt.deadline_ms);
            auto resend_at = Clock::now() + std::chrono::milliseconds(opt.resend_ms);
            auto status_at = Clock::now() + kLongRound;
            std::int64_t drops = command_lane_drops();
            while (!stop && !trial.finished() && links.awaiting() > 0) {  // END_TRIAL ends the round too
                if (ms_until(deadline) <= 0) {
                    // The kernel dropped commands on the lane meanwhile (a flood): a missing answer may have
                    // been among them, so the deadline runs again. Only a deadline without loss detaches, at
                    // this very step, as it would have without the flood.
                    if (command_lane_drops() == drops) break;
                    drops = command_lane_drops();
                    deadline = Clock::now() + std::chrono::milliseconds(opt.deadline_ms);
                }
                if (Clock::now() >= status_at) {
                    // A long round (a slow robot, a flood): the robots that have answered hear the server still.
                    publish_status();
                    status_at = Clock::now() + kLongRound;
                }
                if (Clock::now() >= resend_at) {
                    // UDP may lose a datagram either way; a robot that has
                    // answered this step repeats its command on a repeat.
                    for (int i = 0; i < team; ++i)
                        if (links[i].attached && !links[i].answered) {
                            ++counters.resent;
                            publish_data(i);
                        }
                    resend_at = Clock::now() + std::chrono::milliseconds(opt.resend_ms);
                }
                handle(std::max(1, std::min({ms_until(deadline), ms_until(resend_at), ms_until(status_at)})));
            }
            if (stop || trial.finished()) break;
            for (int i = 0; links.awaiting() > 0 && i < team; ++i)
                if (links[i].attached && !links[i].answered) {
                    ++counters.detaches_deadline;
                    std::string why = "no command for step " + std::to_string(sim.step_index()) + " within " +
                                      std::to_string(opt.deadline_ms) + " ms";
                    if (links[i].refused_in_round > 0)
                        why += "; " + std::to_string(links[i].refused_in_round) + " of its commands were refused, the last because " +
                               links[i].last_refusal;
                    detach(i, why, true);
                }
            trial.step();
            round_open = false;
            if (step_budget > 0) --step_budget;
            after_step();
            act_on_events(stop);
            if (opt.pace > 0.0) keep_pace(stop);
        }
    }

    // Lock-step for watching: no faster than pace x real time (still every command, still deterministic).
    void keep_pace(const std::atomic<bool>& stop) {
        const auto period = std::chrono::duration<double>(sim.world().time_step_s / opt.pace);
        if (paced_from == Clock::time_point{} || paused) paced_from = Clock::now(), paced_steps = 0;
        ++paced_steps;
        const auto due = paced_from + std::chrono::duration_cast<Clock::duration>(period * static_cast<double>(paced_steps));
        while (!stop && Clock::now() < due) handle(std::max(1, ms_until(due)));
    }

    void run_realtime(const std::atomic<bool>& stop) {
        const auto period = std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(sim.world().time_step_s / std::max(1e-6, opt.speedup)));
        // As in lock-step, the trial starts when every robot is there (or the start wait is over).
        wait_for_robots(stop);
        // The watchdog counts from the start, not from a robot's attach during the wait.
        for (int i = 0; i < static_cast<int>(links.size()); ++i)
            if (links[i].attached) links[i].last_command = Clock::now();
        trial.start();
        act_on_events(stop);
        auto next = Clock::now();
        stepping_started = next;
        if (opt.snapshot_every > 0 || opt.snapshot_hz > 0.0) publish_snapshot();
        record_snapshot();
        if (!keep_team(stop, false)) return;
        while (!stop && !trial.finished()) {
            if (!wait_while_paused(stop)) break;
            if (team_gone()) {
                if (!keep_team(stop, true)) break;
                next = Clock::now();  // the wait is not time to catch up on
            }
            for (int i = 0; i < static_cast<int>(links.size()); ++i)
                if (links[i].attached) publish_data(i);
            round_open = true;
            next += period;
            if (paused) next = Clock::now() + period;  // single steps do not race to catch up
            while (!stop && !trial.finished() && Clock::now() < next) handle(std::max(1, ms_until(next)));
            if (stop || trial.finished()) break;  // END_TRIAL ends the period too
            const auto now = Clock::now();
            for (int i = 0; i < static_cast<int>(links.size()); ++i)
                if (links[i].attached && now - links[i].last_command > std::chrono::milliseconds(opt.watchdog_ms)) {
                    // Stale command: stop the motors but keep the robot attached.
                    trial.set_command(i, RobotCommand{});
                    if (links[i].last_command != Clock::time_point{}) ++counters.watchdog_stops;
                    links[i].last_command = Clock::time_point{};
                }
            trial.step();
            round_open = false;
            if (step_budget > 0) --step_budget;
            after_step();
            act_on_events(stop);
        }
    }
};

ArenaServer::ArenaServer(const WorldDef& world, ServerOptions options)
    : impl_(std::make_unique<Impl>(world, std::move(options))) {}
ArenaServer::~ArenaServer() = default;

const Trial& ArenaServer::trial() const { return impl_->trial; }

int ArenaServer::run(const std::atomic<bool>& stop) {
    Impl& s = *impl_;
    if (!s.lcm.good()) {
        std::fprintf(stderr, "troupe-server: cannot open LCM at '%s' (is there a multicast route?)\n", s.opt.lcm_url.c_str());
        return kExitFailure;
    }
    s.subscribe();
    s.started = Clock::now();
    s.publish_geometry();
    s.log("trial " + std::to_string(s.trial_id) + " of world " + s.sim.world().name + ", seed " + std::to_string(s.opt.seed) +
          ", " + (s.opt.mode == ClockMode::LockStep ? "lock-step" : "real time"));
    if (s.opt.mode == ClockMode::LockStep) s.run_lockstep(stop);
    else s.run_realtime(stop);

    if (!s.trial.finished()) s.trial.end(TrialEnd::Interrupted);
    TrialInfo info;
    info.world_file = s.opt.world_file;
    info.world_hash = s.opt.world_file.empty() ? "" : world_file_hash(s.opt.world_file);
    info.mode = s.opt.mode == ClockMode::LockStep ? "lockstep" : "realtime";
    info.wall_time_s = std::chrono::duration<double>(Clock::now() - s.started).count();
    info.stepping_wall_time_s = std::chrono::duration<double>(Clock::now() - s.stepping_started).count();
    info.counters = s.reported_counters().by_name();
    const std::string end_reason(name_of(s.trial.end_reason()));

    // The end, said three times a little apart (the final state with it, when
    // snapshots are on), so that one lost datagram does not leave a robot
    // waiting for a server that has gone, nor a viewer one step short.
    for (int k = 0; k < 3; ++k) {
        if (k > 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        if (s.opt.snapshot_every > 0 || s.opt.snapshot_hz > 0.0) s.publish_snapshot();
        else s.record_snapshot();
        s.publish_status(troupe_lcm::trial_status_t::FINISHED, end_reason);
    }
    s.log("trial ended (" + end_reason + ") at step " + std::to_string(s.sim.step_index()) + ", Util_Final " +
          std::to_string(s.sim.metric().util_final()));
    if (!s.opt.results_path.empty()) {
        try {
            write_file_atomically(s.opt.results_path, results_json(s.trial, info));
        } catch (const std::exception& e) {
            std::fprintf(stderr, "troupe-server: %s\n", e.what());
            return kExitFailure;
        }
    }
    // Stopped before the trial could end (a signal, or no robot left): its results are marked interrupted.
    return status_of(s.trial.end_reason()) == "interrupted" ? kExitServerStopped : kExitOk;
}

}  // namespace troupe
