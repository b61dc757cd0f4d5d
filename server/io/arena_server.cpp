// troupe-server's rooms put together: the transport (server_transport), the
// admission of robots and their commands (robot_admission), the supervisor
// service, the feed for observers (trial_feed, a hook of the trial), the event
// actions, and the step loop with the clock policy of the trial's mode
// (step_loop, clock_policies). Here only what joins them: the subscriptions,
// the feed's outlet, and the trial's ending (said three times, the results file).
#include "arena_server.hpp"

#include "atomic_file.hpp"
#include "clock_policies.hpp"
#include "event_actions.hpp"
#include "event_log.hpp"
#include "exit_status.hpp"
#include "resim_recording.hpp"
#include "results_writer.hpp"
#include "robot_admission.hpp"
#include "server_state.hpp"
#include "server_transport.hpp"
#include "step_loop.hpp"
#include "supervisor_service.hpp"
#include "team_waits.hpp"
#include "trial_feed.hpp"

#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <thread>

namespace troupe {

namespace {

using Clock = ServerState::Clock;

FeedSchedule schedule_of(const ServerOptions& opt) {
    FeedSchedule f;
    f.status_every = opt.status_every;
    f.snapshot_every = opt.snapshot_every;
    f.snapshot_hz = opt.snapshot_hz;
    return f;
}

// The feed's messages go to every observer (the trial's URL, the monitor) and the recording;
// its status says what the server knows of its robots and the messages it refused.
class ServerOutlet final : public TrialFeed::Outlet {
public:
    ServerOutlet(const ServerState& state, ServerTransport& transport) : s_(state), net_(transport) {}
    void publish(const std::string& c, const troupe_lcm::world_geometry_t& m) override { net_.publish_for_observers(c, m); }
    void publish(const std::string& c, const troupe_lcm::trial_status_t& m) override { net_.publish_for_observers(c, m); }
    void publish(const std::string& c, const troupe_lcm::world_snapshot_t& m) override { net_.publish_for_observers(c, m); }
    bool records() const override { return net_.recording(); }
    void record(const std::string& c, const troupe_lcm::world_snapshot_t& m) override { net_.record_only(c, m); }
    TrialFeed::DriverFacts facts() const override {
        const ServerCounters c = net_.reported(s_.counters);
        return {s_.paused, s_.links.attached_count(), c.rejected(), c.clamped};
    }
    void mark_attached(std::vector<std::uint8_t>& attached) const override {
        const std::size_t n = std::min(attached.size(), s_.links.size());
        for (std::size_t i = 0; i < n; ++i) attached[i] = s_.links[static_cast<int>(i)].attached ? 1 : 0;
    }

private:
    const ServerState& s_;
    ServerTransport& net_;
};

}  // namespace

struct ArenaServer::Impl {
    ServerState state;
    ServerTransport net;
    ServerOutlet outlet{state, net};
    TrialFeed feed;
    RobotAdmission admission{state, net};
    SupervisorService supervisor{state, net, feed};
    TeamWaits waits{state, net, feed};
    EventActions events{state, net, admission, waits};
    StepLoop loop{state, net, waits, events};

    std::unique_ptr<ResimRecorder> resim;  // --record FILE.trec

    Impl(const WorldDef& world, ServerOptions opt)
        : state(world, std::move(opt)), net(state.opt),
          feed(outlet, state.opt.channel_prefix, state.trial_id, schedule_of(state.opt), false) {
        state.trial.add_hook(feed);
        if (resim_recording_path(state.opt.record_path)) {
            resim = std::make_unique<ResimRecorder>(state.opt.record_path, resim_header(world));
            resim->watch(state.trial);
        }
    }

    // What a re-simulation needs besides the inputs: the world as loaded, the seed, the robots' controllers.
    ResimHeader resim_header(const WorldDef& world) const {
        const ServerOptions& o = state.opt;
        ResimHeader h = ResimHeader::of_trial(world, o.world_file, o.seed, o.record_algorithm, o.record_params);
        h.channel_prefix = o.channel_prefix;
        h.trial_id = state.trial_id;
        h.feed.status_every = o.status_every;
        h.feed.snapshot_every = o.snapshot_every;
        return h;
    }

    void subscribe() {
        lcm::LCM& lcm = net.base();
        const std::size_t team = state.links.size();
        net.deepen(lcm.subscribe(state.channels.attach(), &RobotAdmission::on_attach, &admission), team);
        // The same request from a client that wants its readings bundled (docs/PROTOCOL.md, "Bundled readings").
        net.deepen(lcm.subscribe(state.channels.attach_bundled(), &RobotAdmission::on_attach, &admission), team);
        // And from a client that sends its commands on its data lane (docs/PROTOCOL.md, "Commands on the data lane").
        net.deepen(lcm.subscribe(state.channels.attach_commands_on_lane(), &RobotAdmission::on_attach, &admission), team);
        net.deepen(lcm.subscribe(state.channels.every_robots_command(), &RobotAdmission::on_command, &admission), team);
        lcm.subscribe(state.channels.detach(), &RobotAdmission::on_detach, &admission);
        lcm.subscribe(state.channels.supervisor(), &SupervisorService::on_supervisor, &supervisor);
        // The robots' STATE is only for watching: the server hears it when it records or mirrors.
        if (net.recording() || net.mirror())
            net.deepen(lcm.subscribe(state.channels.every_robots_state(), &ServerTransport::on_state, &net), team);
        // The lanes queue in the kernel's socket buffer (kLaneReceiveBufferBytes), not in LCM's 30-message queues.
        // A data lane heard for commands (docs/PROTOCOL.md, "Commands on the data lane") takes
        // one-per-robot CMD only; bundles come on the command lane.
        net.on_lane_commands([this](LaneReceiver& lane) {
            lane.subscribe(state.channels.every_robots_command(), &RobotAdmission::on_command, &admission);
        });
        if (LaneReceiver* lane = net.command_lane()) {
            lane->subscribe(state.channels.every_robots_command(), &RobotAdmission::on_command, &admission);
            lane->subscribe(state.channels.command_bundle(), &RobotAdmission::on_command_bundle, &admission);
        }
        if (LaneReceiver* lane = net.state_lane())
            lane->subscribe(state.channels.every_robots_state(), &ServerTransport::on_state, &net);
        if (lcm::LCM* monitor = net.monitor())
            monitor->subscribe(state.channels.supervisor(), &SupervisorService::on_supervisor, &supervisor);
    }
};

ArenaServer::ArenaServer(const WorldDef& world, ServerOptions options)
    : impl_(std::make_unique<Impl>(world, std::move(options))) {}
ArenaServer::~ArenaServer() = default;

const Trial& ArenaServer::trial() const { return impl_->state.trial; }

int ArenaServer::run(const std::atomic<bool>& stop) {
    Impl& impl = *impl_;
    ServerState& s = impl.state;
    if (!impl.net.good()) {
        std::fprintf(stderr, "troupe-server: cannot open LCM at '%s' (is there a multicast route?)\n", s.opt.lcm_url.c_str());
        return kExitFailure;
    }
    impl.subscribe();
    s.started = Clock::now();
    impl.feed.open(s.trial);
    s.log("trial " + std::to_string(s.trial_id) + " of world " + s.sim.world().name + ", seed " + std::to_string(s.opt.seed) +
          ", " + (s.opt.mode == ClockMode::LockStep ? "lock-step" : "real time"));
    if (s.opt.mode == ClockMode::LockStep) {
        LockStepClock clock(s, impl.net, impl.waits, impl.admission, impl.loop, impl.feed);
        impl.loop.run(clock, stop);
    } else {
        RealTimeClock clock(s, impl.net, impl.waits);
        impl.loop.run(clock, stop);
    }

    if (!s.trial.finished()) s.trial.end(TrialEnd::Interrupted);
    TrialInfo info;
    info.world_file = s.opt.world_file;
    info.world_hash = s.opt.world_file.empty() ? "" : world_file_hash(s.opt.world_file);
    info.mode = s.opt.mode == ClockMode::LockStep ? "lockstep" : "realtime";
    info.wall_time_s = std::chrono::duration<double>(Clock::now() - s.started).count();
    info.stepping_wall_time_s = std::chrono::duration<double>(Clock::now() - s.stepping_started).count();
    info.counters = impl.net.reported(s.counters).by_name();
    if (s.opt.round_times) {
        const RoundTimes& t = impl.loop.round_times();
        info.round_times_us = {{"prepare", t.prepare}, {"readings_out", t.readings_out}, {"await", t.await}, {"step", t.step}, {"round", t.round}};
    }
    const std::string end_reason(name_of(s.trial.end_reason()));

    // The end, said three times a little apart (the final state with it, when
    // snapshots are on), so that one lost datagram does not leave a robot
    // waiting for a server that has gone, nor a viewer one step short.
    for (int k = 0; k < 3; ++k) {
        if (k > 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        impl.feed.announce_end(s.trial);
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
