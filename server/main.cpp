// troupe-server: loads a world file and serves the trial over LCM.
#include "cli_parse.hpp"
#include "worker_pool.hpp"
#include "channel_prefix.hpp"
#include "arena_server.hpp"
#include "event_log.hpp"
#include "exit_status.hpp"
#include "message_auth.hpp"
#include "world_keys.hpp"
#include "world_loader.hpp"
#include "main_guard.hpp"

#include <CLI/CLI.hpp>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

// main's body; main below runs it inside run_main (common/main_guard.hpp).
static int program_main(int argc, char** argv) {
    CLI::App app{"troupe-server: simulates a troupe world in Box2D and serves each robot's devices over LCM.\n"
                 "Lock-step (default) waits for every attached robot's command each step; real time steps at\n"
                 "wall-clock pace. See docs/PROTOCOL.md for channels and messages."};
    std::string world_path;
    troupe::ServerOptions opt;
    bool lockstep = false;
    double realtime = 0.0;
    bool print_keys = false;
    app.add_flag("--world-keys", print_keys, "Print the table of the world file's numeric keys (docs/WORLDS.md) and exit");
    app.add_option("world", world_path, "World file (YAML, docs/WORLDS.md; or a Stage .world, converted in memory: docs/STAGE.md)")->check(CLI::ExistingFile);
    app.add_option("--seed", opt.seed, "Trial seed: every random stream derives from it")->capture_default_str();
    app.add_flag("--lockstep", lockstep, "Lock-step clock (the default)");
    app.add_option("--realtime", realtime, "Real-time clock at SPEEDUP x wall-clock pace")
        ->expected(0, 1)->default_str("1")->check(CLI::PositiveNumber);
    app.add_option("--pace", opt.pace, "Lock-step: at most PACE simulated seconds per wall second, for watching (default: as fast as the robots answer)")
        ->check(CLI::PositiveNumber);
    app.add_option("--lcm-url", opt.lcm_url, "LCM URL, e.g. udpm://239.255.76.67:7667?ttl=0 (default: LCM's own)");
    app.add_option("--monitor-url", opt.monitor_url,
                   "Also publish GEOMETRY, WORLD and STATUS on this LCM URL and hear SUPERVISOR there: for viewers that must not load the trial's own traffic");
    app.add_flag("--monitor-lanes", opt.monitor_lanes,
                 "Also copy every robot's DATA, CMD and STATE to the monitor URL: lcm-spy or lcm-logger there sees the whole trial");
    bool no_lanes = false;
    app.add_flag("--no-lanes", no_lanes, "Serve every robot on the one LCM URL, whatever its attach asks (docs/PROTOCOL.md, \"Lanes\")");
    app.add_option("--channel-prefix", opt.channel_prefix, "Prefix of every channel name")->capture_default_str();
    app.add_option("--results", opt.results_path, "Write the results JSON here at trial end (atomically)");
    app.add_option("--record", opt.record_path,
                   "Record every message the server sends and receives (the robots' STATE too) to this LCM event log (FILE.tlog: "
                   "the compact format); FILE.trec: the trial's inputs alone, replayed by re-simulating (needs --record-robots; docs/VIEWER.md)");
    app.add_option("--record-robots", opt.record_algorithm,
                   "With --record FILE.trec: the robots run troupe's controllers of this algorithm, as troupe-robot does (lock-step only)");
    app.add_option("--record-params", opt.record_params, "With --record FILE.trec: the robots' parameter file (default: the controllers' defaults)")
        ->check(CLI::ExistingFile);
    app.add_option("--deadline-ms", opt.deadline_ms, "Lock-step: time a robot has to answer one step before it is detached")
        ->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--resend-ms", opt.resend_ms,
                   "Lock-step: the longest a robot that has not answered waits for its readings again (lost datagrams), and the "
                   "wait before its answers have been timed; in between, the wait adapts to its answer times")
        ->capture_default_str()->check(CLI::PositiveNumber);
    double resend_min_ms = opt.resend_min_us / 1000.0;
    app.add_option("--resend-min-ms", resend_min_ms,
                   "Lock-step: the shortest wait before readings go again to a robot that has not answered (and the least margin over its answer time)")
        ->capture_default_str()->check(CLI::Range(0.01, 60000.0));
    app.add_option("--spin-us", opt.spin_us,
                   "Lock-step: after a round's readings go out, wait for the commands this long without sleeping, then sleep, "
                   "while every robot is on a data lane (for a trial alone on its machine: spinning takes a core from anything "
                   "beside it; the trial is the same)")
        ->capture_default_str()->check(CLI::Range(0, 100000));
    app.add_option("--start-wait-ms", opt.start_wait_ms, "Lock-step: wait this long for every robot to attach, then start anyway")
        ->capture_default_str()->check(CLI::NonNegativeNumber);
    app.add_option("--watchdog-ms", opt.watchdog_ms, "Real time: stop a robot whose latest command is older than this")
        ->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--status-every", opt.status_every, "Publish STATUS every N steps (0: only on changes and at the end)")
        ->capture_default_str()->check(CLI::NonNegativeNumber);
    app.add_option("--snapshot-every", opt.snapshot_every, "Publish the WORLD snapshot every N steps (0: never)")
        ->capture_default_str()->check(CLI::NonNegativeNumber);
    app.add_option("--snapshot-hz", opt.snapshot_hz, "Also publish WORLD at most this often per wall second (for watching a fast trial; 0: off)")
        ->capture_default_str()->check(CLI::NonNegativeNumber);
    std::string secret_file;
    app.add_option("--secret-file", secret_file,
                   "Take attach requests, commands, detaches and supervisor messages only with a MAC of this secret (docs/PROTOCOL.md, \"Authentication\")");
    app.add_option("--threads", opt.threads,
                   "Threads that sense the robots, this one included (0: the machine's cores); any number gives the same "
                   "trial bit for bit. The default leaves the other cores to the robots' processes")
        ->capture_default_str()->check(CLI::Range(0, 1024));
    double time_limit_s = 0;
    app.add_option("--time-limit-s", time_limit_s,
                   "Override the world's time limit, its safety net (simulated seconds, as the world's time_limit_s)");
    app.add_flag("--round-times", opt.round_times,
                 "Keep where each round's wall time goes (readings out, the wait for the robots, the step, the round) "
                 "and write its percentiles to the results file as round_times_us");
    app.add_flag("--quiet", opt.quiet, "Print only errors");
    app.set_version_flag("--version", TROUPE_VERSION);
    TROUPE_CLI_PARSE(app, argc, argv)
    if (opt.threads == 0) opt.threads = troupe::machine_threads();
    opt.resend_min_us = static_cast<int>(std::lround(resend_min_ms * 1000.0));
    if (opt.resend_min_us > std::int64_t{opt.resend_ms} * 1000) {
        std::fprintf(stderr, "troupe-server: --resend-min-ms (%g) is more than --resend-ms (%d)\n", resend_min_ms, opt.resend_ms);
        return troupe::kExitUsage;
    }
    if (const std::string why = troupe::channel_prefix_error(opt.channel_prefix); !why.empty()) {
        std::fprintf(stderr, "troupe-server: --channel-prefix: %s\n", why.c_str());
        return troupe::kExitUsage;
    }
    if (print_keys) {
        std::fputs(troupe::world_keys_markdown().c_str(), stdout);
        return troupe::kExitOk;
    }
    if (world_path.empty()) {
        std::fprintf(stderr, "troupe-server: a world file is required (see --help)\n");
        return troupe::kExitUsage;
    }

    if (lockstep && app.count("--realtime") > 0) {
        std::fprintf(stderr, "troupe-server: --lockstep and --realtime exclude each other\n");
        return troupe::kExitUsage;
    }
    if (app.count("--realtime") > 0 && opt.spin_us > 0) {
        std::fprintf(stderr, "troupe-server: --spin-us is for lock-step: in real time the server sleeps until each step is due\n");
        return troupe::kExitUsage;
    }
    if (app.count("--realtime") > 0) {
        opt.mode = troupe::ClockMode::RealTime;
        opt.speedup = realtime > 0.0 ? realtime : 1.0;
    }
    opt.world_file = world_path;
    opt.lanes = !no_lanes;
    if (troupe::resim_recording_path(opt.record_path)) {
        if (opt.record_algorithm.empty()) {
            std::fprintf(stderr, "troupe-server: --record %s keeps the trial's inputs alone, and its replay runs the robots' controllers "
                                 "again: say which with --record-robots ALGORITHM\n", opt.record_path.c_str());
            return troupe::kExitUsage;
        }
        if (opt.mode != troupe::ClockMode::LockStep) {
            std::fprintf(stderr, "troupe-server: --record %s needs lock-step: in real time the robots' commands meet the steps "
                                 "where the network puts them, and a re-simulation could not find them again\n", opt.record_path.c_str());
            return troupe::kExitUsage;
        }
    } else if (!opt.record_algorithm.empty() || !opt.record_params.empty()) {
        std::fprintf(stderr, "troupe-server: --record-robots and --record-params are for a re-simulation recording (--record FILE.trec)\n");
        return troupe::kExitUsage;
    }
    if (opt.monitor_lanes && opt.monitor_url.empty()) {
        std::fprintf(stderr, "troupe-server: --monitor-lanes needs --monitor-url\n");
        return troupe::kExitUsage;
    }

    if (!secret_file.empty()) {
        try {
            opt.secret = troupe::TrialSecret::from_file(secret_file);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "troupe-server: --secret-file: %s\n", e.what());
            return troupe::kExitUsage;
        }
    }

    troupe::WorldDef world;
    try {
        world = troupe::load_world_file(world_path);
    } catch (const troupe::WorldFileError& e) {
        std::fprintf(stderr, "troupe-server: %s\n", e.what());
        return troupe::kExitUsage;
    }
    if (app.count("--time-limit-s") > 0) {
        // The world key's own range and words, so the option and the file take the same values.
        const troupe::WorldKey& key = *troupe::find_world_key("time_limit_s");
        if (const std::string why = troupe::value_error(key, time_limit_s); !why.empty()) {
            std::fprintf(stderr, "troupe-server: --time-limit-s %s\n", why.c_str());
            return troupe::kExitUsage;
        }
        world.time_limit_s = time_limit_s;
        // As the world file's own limit: no scripted event may lie at or past it (it would never happen).
        for (const troupe::WorldEvent& e : world.events)
            if (e.step >= world.time_limit_steps()) {
                std::fprintf(stderr, "troupe-server: --time-limit-s %s: the world's %s event at step %lld lies at or past it (step %lld)\n",
                             troupe::number_text(time_limit_s).c_str(), std::string(troupe::name_of(e.kind)).c_str(),
                             static_cast<long long>(e.step), static_cast<long long>(world.time_limit_steps()));
                return troupe::kExitUsage;
            }
    }
    // Every robot the trial may have, at the start or by a join, must have channels LCM takes under this prefix.
    std::vector<std::string> names;
    for (const troupe::RobotDef& r : world.robots) names.push_back(r.name);
    for (const troupe::WorldEvent& e : world.events)
        if (e.kind == troupe::EventKind::RobotJoin) names.push_back(e.robot);
    for (const std::string& name : names)
        if (const std::string why = troupe::robot_name_error(opt.channel_prefix, name); !why.empty()) {
            std::fprintf(stderr, "troupe-server: %s: %s\n", world_path.c_str(), why.c_str());
            return troupe::kExitUsage;
        }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    try {
        troupe::ArenaServer server(world, opt);
        return server.run(g_stop);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "troupe-server: %s\n", e.what());
        return troupe::kExitFailure;
    }
}

int main(int argc, char** argv) {
    return troupe::run_main("troupe-server", [&] { return program_main(argc, argv); });
}
