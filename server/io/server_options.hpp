// How a troupe-server trial is served: the URLs, the clock (lock-step or real
// time) and its timings, what goes to observers and how often, the secret.
// Plain data, filled in by server/main.cpp's command line (or a test).
#pragma once

#include "channels.hpp"
#include "message_auth.hpp"

#include <cstdint>
#include <string>

namespace troupe {

enum class ClockMode { LockStep, RealTime };

struct ServerOptions {
    std::string lcm_url;             // "" = LCM's default
    std::string monitor_url;         // "" = none; else GEOMETRY, WORLD and STATUS go there too, and SUPERVISOR is heard there:
                                     // a viewer on it watches without joining (and slowing) the trial's traffic
    bool monitor_lanes = false;      // also copy the robots' DATA, CMD and STATE to the monitor: the whole trial on one URL
    std::string channel_prefix = std::string(kDefaultChannelPrefix);
    bool lanes = true;               // hear CMD on the command lane and serve data lanes (lcm_lanes.hpp) when robots ask
    ClockMode mode = ClockMode::LockStep;
    double speedup = 1.0;            // real-time mode: simulated seconds per wall second
    double pace = 0.0;               // lock-step: at most this many simulated seconds per wall second (0: as fast as the robots answer)
    std::uint64_t seed = 1;
    std::string results_path;        // "" = no results file
    std::string record_path;         // "" = no recording; else every message sent and received, as an LCM event log
                                     // (a compact one for .tlog); for .trec the trial's inputs (resim_recording.hpp)
    std::string record_algorithm;    // .trec: the robots' controllers, troupe's algorithm of this name, as troupe-robot runs them
    std::string record_params;       // .trec: and their parameter file ("" = the defaults)
    std::string world_file;          // for the results file
    int deadline_ms = 1000;          // lock-step: time a robot has to answer one step
    // Lock-step: re-publish a step's readings to a robot that has not answered, after its retransmission timeout
    // (proto_lcm/retransmit_timer.hpp): from its measured answer times, at least resend_min_us, at most resend_ms
    // (also the timeout before the first measurement), doubled for each copy of the round.
    int resend_ms = 100;
    int resend_min_us = 250;
    // Lock-step: after a round's readings go out, poll for the commands this long without sleeping, then sleep
    // until they come (0: sleep at once), while every robot is on a lane. For a trial alone on its machine; it
    // takes a core from anything beside it.
    int spin_us = 0;
    int start_wait_ms = 10000;       // lock-step: how long to wait for every robot before starting anyway
    int watchdog_ms = 500;           // real-time: a command older than this stops the robot
    int status_every = 10;           // publish STATUS every N steps
    int snapshot_every = 10;         // publish WORLD every N steps (0 = never)
    double snapshot_hz = 0.0;        // also publish WORLD at most this often per wall second, whatever the pace (0 = off): for watching
    TrialSecret secret;              // empty: no MACs asked for; else what robots and supervisors send must carry one
    int threads = 1;                 // sensing threads in all (Simulation::set_threads); the robots' processes want the other cores
    bool round_times = false;        // results.json's round_times_us: where each round's wall time went
    bool quiet = false;
};

}  // namespace troupe
