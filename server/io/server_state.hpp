// What the rooms of troupe-server share: the trial, its options and id, every
// robot's link, the counters, and the flags of the round and of the
// supervisor. Plain data with no behaviour of its own: admission
// (robot_admission), the supervisor service, the event actions and the clock
// policies each act on it, and arena_server puts them together.
#pragma once

#include "channels.hpp"
#include "receive.hpp"
#include "robot_links.hpp"
#include "server_counters.hpp"
#include "server_options.hpp"
#include "trial.hpp"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace troupe {

struct ServerState {
    using Clock = std::chrono::steady_clock;

    ServerState(const WorldDef& world, ServerOptions options)
        : trial(world, options.seed), sim(trial.sim()), opt(std::move(options)), channels(opt.channel_prefix), links(channels, !opt.secret.empty()) {
        for (const RobotDef& r : world.robots) links.add(r.name);
        sim.set_threads(opt.threads);
    }

    Trial trial;
    Simulation& sim;
    const ServerOptions opt;
    const std::int64_t trial_id = random_nonce();
    const Channels channels;
    RobotLinks links;
    ServerCounters counters;
    bool paused = false;
    std::int64_t step_budget = 0;  // steps to take while paused
    // Whether the current step's DATA has gone out (and its commands are awaited): a robot
    // attaching then gets its first DATA at the next step.
    bool round_open = false;
    Clock::time_point started = Clock::now();
    Clock::time_point stepping_started = Clock::now();  // after the wait for robots

    const std::string& robot_name(int i) const { return sim.world().robots[static_cast<std::size_t>(i)].name; }
    void log(const std::string& text) const {
        if (!opt.quiet) std::fprintf(stderr, "troupe-server: %s\n", text.c_str());
    }
};

}  // namespace troupe
