// troupe-run: the experiment runner.
//   troupe-run trial WORLD --algorithm A --seed S [--robots N] [--params F] [--out DIR]
//   troupe-run experiment FILE [--jobs J] [--shard K/N] [--out DIR]
//   troupe-run merge DIR... --out DIR
//   troupe-run score < requests.jsonl   (one in-process trial per JSON line; a tuner's worker)
#include "cli_parse.hpp"
#include "eta_estimator.hpp"
#include "experiment.hpp"
#include "score_worker.hpp"
#include "summary.hpp"
#include "trial_runner.hpp"

#include "algorithms.hpp"
#include "atomic_file.hpp"
#include "child_process.hpp"
#include "exit_status.hpp"
#include "lcm_lanes.hpp"
#include "number_keys.hpp"
#include "params.hpp"
#include "strict_yaml.hpp"
#include "world_loader.hpp"
#include "main_guard.hpp"

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <set>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

#ifndef TROUPE_VERSION
#define TROUPE_VERSION "unknown"
#endif

namespace {

namespace fs = std::filesystem;
using namespace troupe::run;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::string self_path() { return fs::read_symlink("/proc/self/exe").string(); }
std::string bin_dir() { return fs::path(self_path()).parent_path().string(); }
// The scripts troupe-run starts (in_netns.sh, plot_results.py) live beside the
// programs, in ../share/troupe, in the build tree as in an installed one.
std::string share_file(const std::string& name) {
    return (fs::path(bin_dir()).parent_path() / "share" / "troupe" / name).string();
}
void write_atomically(const fs::path& path, const std::string& text) { troupe::write_file_atomically(path.string(), text); }

std::string duration(double s) {
    char b[32];
    if (s < 0) return "?";
    if (s >= 3600) std::snprintf(b, sizeof b, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
    else std::snprintf(b, sizeof b, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
    return b;
}

// Writes trials.csv, summary.csv, summary.md and the figures for root; prints the table.
void write_outputs(const std::string& root, const std::string& title, const std::set<std::string>* keys,
                   const std::map<std::string, int>& expected, bool plots) {
    std::vector<TrialRecord> records = read_trials(root);
    if (keys) std::erase_if(records, [&](const TrialRecord& r) { return !keys->count(r.key); });
    const std::vector<CellSummary> cells = summarise(records, expected);
    write_atomically(fs::path(root) / "trials.csv", trials_csv(records));
    write_atomically(fs::path(root) / "summary.csv", summary_csv(cells));
    std::vector<std::string> figures;
    if (plots) {
        const std::string script = share_file("plot_results.py");
        troupe::Process plot({"/usr/bin/python3", script, root}, (fs::path(root) / "plots.log").string());
        if (plot.wait_for(std::chrono::minutes(5)) == 0) {
            std::ifstream list(fs::path(root) / "figures.txt");
            for (std::string f; std::getline(list, f);)
                if (!f.empty()) figures.push_back(f);
        } else {
            std::fprintf(stderr, "troupe-run: the figures could not be drawn (see %s/plots.log)\n", root.c_str());
        }
    }
    write_atomically(fs::path(root) / "summary.md", summary_markdown(title, cells, records, figures));
    std::printf("%s", summary_table(cells).c_str());
    std::printf("summary: %s/summary.md", root.c_str());
    if (!figures.empty()) std::printf("  figures: %s/figures/", root.c_str());
    std::printf("\n");
}

int cmd_trial(const TrialSpec& spec, const std::string& out, const std::string& engine, const std::string& url,
              double timeout_s, bool record, const std::string& launcher, const std::vector<std::string>& hosts,
              const std::string& record_format, int threads, int spin_us) {
    RunOptions opt{engine, bin_dir(), url, timeout_s, record, launcher, hosts};
    opt.record_format = record_format;
    opt.threads = threads;
    opt.spin_us = spin_us;
    const TrialOutcome o = run_trial(spec, out, opt, g_stop);
    if (!o.ok) std::fprintf(stderr, "troupe-run: trial %s failed: %s\n", spec.key.c_str(), o.reason.c_str());
    else std::fprintf(stderr, "troupe-run: trial done: %s/results.json\n", out.c_str());
    return o.ok ? troupe::kExitOk : troupe::kExitFailure;
}

int cmd_experiment(const std::string& file, const std::string& engine, int jobs, const std::string& shard_text,
                   std::string out, double timeout_s, bool plots, int port_base, bool record, const std::string& record_format,
                   const std::string& launcher,
                   const std::vector<std::string>& hosts, int threads, int spin_us) {
    ExperimentDef e;
    try {
        e = load_experiment_file(file);
    } catch (const ExperimentFileError& err) {
        std::fprintf(stderr, "troupe-run: %s\n", err.what());
        return troupe::kExitUsage;
    }
    std::vector<TrialSpec> trials = expand(e, TROUPE_VERSION);
    // Each reading and layout, as one trial of it would see its world and parameters: keys that
    // are each in range can still not hold together (a turn rate's minimum above its maximum).
    std::set<std::string> checked;
    std::map<std::string, double> world_time_limit_s;  // by checked cell: the world's limit as run, for the progress line
    std::map<std::string, double> world_area_per_robot_m2;  // by checked cell: the arena each robot searches, for the progress line
    auto checked_cell = [](const TrialSpec& t) {
        return t.world + "|" + t.params + "|" + t.reading + "|" + std::to_string(t.layout) + "|" + std::to_string(t.robots) + "|" +
               t.condition + "|" + troupe::number_text_exact(t.time_limit_s);
    };
    for (const TrialSpec& t : trials) {
        const std::string cell = checked_cell(t);
        if (!checked.insert(cell).second) continue;
        try {
            std::vector<std::string> names;
            const std::string world = world_as_run(t, names);
            const troupe::WorldDef w = world.empty() ? troupe::load_world_file(t.world) : troupe::load_world_text(world, t.world);
            world_time_limit_s[cell] = w.time_limit_s;
            if (!w.robots.empty()) world_area_per_robot_m2[cell] = w.arena.width_m * w.arena.height_m / static_cast<double>(w.robots.size());
            const std::string params = params_as_run(t);
            if (!params.empty()) troupe::client::load_params_text(params, t.params.empty() ? "the default parameters" : t.params);
        } catch (const std::exception& err) {
            std::fprintf(stderr, "troupe-run: %s: %s%s%s: %s\n", file.c_str(), t.world_name.c_str(),
                         t.reading.empty() ? "" : (", reading " + t.reading).c_str(),
                         t.layout == kOwnLayout ? "" : (", layout " + std::to_string(t.layout)).c_str(), err.what());
            return troupe::kExitUsage;
        }
    }
    if (!shard_text.empty()) {
        const auto [k, n] = parse_shard(shard_text);
        trials = shard(trials, k, n);
    }
    if (out.empty()) out = (fs::path("results") / e.name).string();
    const fs::path trials_dir = fs::path(out) / "trials";
    fs::create_directories(trials_dir);

    std::set<std::string> keys;
    std::map<std::string, int> expected;
    std::vector<TrialSpec> todo;
    int already = 0;
    EtaEstimator eta(jobs);
    for (const TrialSpec& t : trials) eta.set_area_per_robot(t.cell(), world_area_per_robot_m2[checked_cell(t)]);
    // A trial's cell but for its world: what the progress line compares across worlds.
    auto kind_of = [](const TrialSpec& t) { return t.cell().substr(t.world_name.size()); };
    for (const TrialSpec& t : trials) {
        keys.insert(t.key);
        ++expected[t.cell()];
        bool done = false;
        if (fs::exists(trials_dir / t.key / "trial.json")) {
            try {
                const TrialRecord r = read_trial((trials_dir / t.key).string());
                done = r.ok();
                // A trial an earlier run finished: its length and speed tell of the rest.
                if (done && r.outcome != "interrupted")
                    eta.add_earlier(t.cell(), t.world_name, kind_of(t), r.sim_time_s, r.engine == engine ? r.wall_time_s : 0);
            } catch (...) {}
        }
        if (done) ++already;
        else todo.push_back(t);
    }
    // The same trials (the same keys) in the other results folders beside this one, e.g. an
    // earlier run on the other engine: results are deterministic, so their lengths are these'.
    std::map<std::string, double> known_length_s;
    try {
        fs::path here = fs::absolute(out).lexically_normal();
        if (here.filename().empty()) here = here.parent_path();  // "--out results/paper/": the folder, not its inside
        for (const fs::directory_entry& sibling : fs::directory_iterator(here.parent_path())) {
            const fs::path theirs = sibling.path() / "trials";
            if (sibling.path().lexically_normal() == here || !fs::is_directory(theirs)) continue;
            for (const TrialSpec& t : todo) {
                if (known_length_s.count(t.key) || !fs::exists(theirs / t.key / "results.json")) continue;
                try {
                    const TrialRecord r = read_trial((theirs / t.key).string());
                    if (!r.ok() || r.outcome == "interrupted" || r.sim_time_s <= 0) continue;
                    known_length_s[t.key] = r.sim_time_s;
                    eta.add_earlier(t.cell(), t.world_name, kind_of(t), r.sim_time_s, r.engine == engine ? r.wall_time_s : 0);
                } catch (const std::exception&) {
                    // A damaged folder of another run tells nothing.
                }
            }
        }
    } catch (const fs::filesystem_error&) {
        // An unreadable folder beside this one: the progress line goes on without it.
    }
    if (!known_length_s.empty())
        std::fprintf(stderr, "troupe-run: lengths of %zu trials to run known from results beside %s (for the progress line)\n",
                     known_length_s.size(), out.c_str());
    auto known_s = [&](const TrialSpec& t) {
        const auto it = known_length_s.find(t.key);
        return it != known_length_s.end() ? it->second : 0.0;
    };
    auto time_limit_s = [&](const TrialSpec& t) { return world_time_limit_s[checked_cell(t)]; };
    std::fprintf(stderr, "troupe-run: %s: %zu trials, %d already done, %zu to run with %d jobs (engine %s)\n",
                 e.name.c_str(), trials.size(), already, todo.size(), jobs, engine.c_str());

    struct Running {
        TrialSpec spec;
        std::unique_ptr<troupe::Process> process;
        int slot;
        fs::path partial;
        Clock::time_point started;
        double sim_done_s = 0;  // from its progress file
    };
    std::vector<Running> running;
    std::vector<int> free_slots;
    for (int s = jobs - 1; s >= 0; --s) free_slots.push_back(s);
    std::size_t next = 0;
    int done = 0, failed = 0;
    const auto started = Clock::now();
    const bool tty = ::isatty(2);
    // The progress line counts expected work, simulated time (tools/runner/eta_estimator.hpp).
    auto progress = [&](bool final_line) {
        const int total = static_cast<int>(todo.size());
        const int width = 30;
        const auto now = Clock::now();
        std::vector<TrialWork> in_slots, waiting;
        for (Running& r : running) {
            r.sim_done_s = std::max(r.sim_done_s, read_trial_progress_s(r.partial.string()));
            in_slots.push_back({r.spec.cell(), r.spec.world_name, kind_of(r.spec), time_limit_s(r.spec), r.sim_done_s, std::chrono::duration<double>(now - r.started).count(), known_s(r.spec)});
        }
        for (std::size_t i = next; i < todo.size(); ++i) waiting.push_back({todo[i].cell(), todo[i].world_name, kind_of(todo[i]), time_limit_s(todo[i]), 0, 0, known_s(todo[i])});
        const EtaEstimate estimate = eta.estimate(in_slots, waiting);
        const double fraction = next >= todo.size() && running.empty() ? 1.0 : estimate.fraction_done();
        const int filled = fraction >= 0 ? static_cast<int>(width * std::clamp(fraction, 0.0, 1.0))
                                         : (total ? width * (done + failed) / total : width);
        const double elapsed = std::chrono::duration<double>(now - started).count();
        const std::string share = fraction >= 0 ? std::to_string(static_cast<int>(100 * fraction)) + " %" : "?";
        std::fprintf(stderr, "%s[%s%s] %d/%d done, %zu running, %d failed, %s of the work, elapsed %s, ETA %s%s", tty ? "\r" : "",
                     std::string(static_cast<std::size_t>(filled), '#').c_str(),
                     std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, total, running.size(),
                     failed, share.c_str(), duration(elapsed).c_str(), duration(estimate.remaining_wall_s).c_str(),
                     tty && !final_line ? "" : "\n");
        std::fflush(stderr);
    };
    // A terminal's line is redrawn every second; a log's gets a line when a trial starts or
    // ends, and every 30 s between (a tail of long trials is not silent).
    const auto redraw_every = tty ? std::chrono::seconds(1) : std::chrono::seconds(30);
    auto last_drawn = Clock::now();

    while ((next < todo.size() || !running.empty()) && !g_stop) {
        bool changed = false;
        for (std::size_t i = 0; i < running.size();) {
            Running& r = running[i];
            if (r.process->running()) { ++i; continue; }
            if (!fs::exists(r.partial / "trial.json"))
                record_failed_trial(r.spec, r.partial.string(), engine,
                                    "troupe-run trial exited with status " + std::to_string(r.process->wait_for(std::chrono::milliseconds(0))) +
                                        " without a record (see runner.log)");
            bool ok = false;
            double sim_time_s = r.sim_done_s;
            try {
                const TrialRecord finished = read_trial(r.partial.string());
                ok = finished.ok();
                if (finished.sim_time_s > 0) sim_time_s = finished.sim_time_s;
            } catch (...) {}
            eta.add_finished(r.spec.cell(), r.spec.world_name, kind_of(r.spec), sim_time_s, std::chrono::duration<double>(Clock::now() - r.started).count(), ok);
            const fs::path final_dir = trials_dir / (r.spec.key + (ok ? "" : ".failed"));
            fs::remove_all(final_dir);
            fs::rename(r.partial, final_dir);  // a whole folder appears at once
            if (ok) {
                ++done;
                fs::remove_all(trials_dir / (r.spec.key + ".failed"));
            } else {
                ++failed;
                std::fprintf(stderr, "%stroupe-run: trial %s failed (log: %s/trial.log)\n", tty ? "\n" : "", r.spec.key.c_str(),
                             final_dir.string().c_str());
            }
            free_slots.push_back(r.slot);
            running.erase(running.begin() + static_cast<long>(i));
            changed = true;
        }
        while (next < todo.size() && !free_slots.empty()) {
            const TrialSpec& t = todo[next++];
            const int slot = free_slots.back();
            free_slots.pop_back();
            const fs::path partial = trials_dir / (t.key + ".partial");
            fs::remove_all(partial);
            fs::create_directories(partial);
            // A trial's lanes take the ports above its base port (common/lcm_lanes.hpp).
            // With robots on other hosts the trial's traffic must leave this one (ttl=1) and
            // cannot live in a private network namespace: its ports and trial id keep it apart.
            const bool remote = !launcher.empty();
            const std::string url = "udpm://239.255.76.67:" + std::to_string(port_base + slot * troupe::kPortsPerTrial) +
                                    (remote ? "?ttl=1" : "?ttl=0");
            std::vector<std::string> args{self_path(), "trial", t.world, "--engine", engine,
                                          "--algorithm", t.algorithm, "--seed", std::to_string(t.seed), "--robots",
                                          std::to_string(t.robots), "--time-limit-s", std::to_string(t.time_limit_s),
                                          "--out", partial.string(), "--lcm-url", url, "--timeout-s", std::to_string(timeout_s),
                                          "--key", t.key, "--index", std::to_string(t.index), "--trial-number",
                                          std::to_string(t.trial), "--world-name", t.world_name};
            // Over LCM each trial gets a network namespace of its own (its traffic stays in it).
            if (engine == "lcm" && !remote) args.insert(args.begin(), share_file("in_netns.sh"));
            if (remote) args.insert(args.end(), {"--launcher", launcher});
            if (remote && !hosts.empty()) {
                std::string list;
                for (const std::string& h : hosts) list += (list.empty() ? "" : ",") + h;
                args.insert(args.end(), {"--hosts", list});
            }
            if (!t.params.empty()) args.insert(args.end(), {"--params", t.params});
            if (record) args.insert(args.end(), {"--record", "--record-format", record_format});
            // Trials side by side take a core each; one trial alone may take them all (in process).
            args.insert(args.end(), {"--threads", std::to_string(threads > 0 ? threads : (jobs > 1 ? 1 : 0))});
            if (spin_us > 0) args.insert(args.end(), {"--spin-us", std::to_string(spin_us)});
            if (!t.condition.empty()) args.insert(args.end(), {"--condition", t.condition});
            if (!t.reading.empty()) args.insert(args.end(), {"--reading", t.reading});
            for (const Setting& s : t.settings) args.insert(args.end(), {"--set", s.key + "=" + troupe::number_text_exact(s.value)});
            if (t.layout != kOwnLayout) args.insert(args.end(), {"--layout", std::to_string(t.layout)});
            if (!t.events_yaml.empty()) {
                const std::string events = (partial / "events.yaml").string();
                YAML::Node doc;
                doc["events"] = YAML::Load(t.events_yaml);
                std::ofstream(events) << doc << "\n";
                args.insert(args.end(), {"--events", events});
            }
            running.push_back({t, std::make_unique<troupe::Process>(args, (partial / "runner.log").string()), slot, partial, Clock::now()});
            changed = true;
        }
        if (changed || Clock::now() - last_drawn >= redraw_every) {
            progress(false);
            last_drawn = Clock::now();
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (g_stop) {
        for (Running& r : running) r.process->kill_group(SIGTERM);
        for (Running& r : running) {
            if (r.process->wait_for(std::chrono::seconds(10)) < 0) r.process->kill_group(SIGKILL);
            fs::remove_all(r.partial);
        }
        running.clear();
    }
    if (tty || todo.empty()) progress(true);
    write_outputs(out, "Experiment " + e.name, &keys, expected, plots);
    if (g_stop) {
        std::fprintf(stderr, "troupe-run: interrupted; %d trials finished this run are kept; run again to finish the rest\n", done);
        return troupe::kExitInterrupted;
    }
    return failed > 0 ? troupe::kExitFailure : troupe::kExitOk;
}

// Each trial folder arrives whole or not at all (copied beside its place, flushed, renamed);
// a trial whose results are damaged is left out with a message, and the status says so.
int cmd_merge(const std::vector<std::string>& dirs, const std::string& out, bool plots) {
    const fs::path trials_dir = fs::path(out) / "trials";
    fs::create_directories(trials_dir);
    int copied = 0, left_out = 0;
    for (const std::string& d : dirs)
        for (const TrialRecord& r : read_trials(d)) {
            const fs::path from = r.dir;
            if (r.damaged) {
                std::fprintf(stderr, "troupe-run: merge: leaving out %s: %s\n", from.string().c_str(), r.reason.c_str());
                ++left_out;
                continue;
            }
            const fs::path to = trials_dir / from.filename();
            if (fs::exists(to)) {
                // Keep one copy of a trial; an ok one wins over a failed one, and a whole one over a damaged one.
                bool keep = false;
                try {
                    const TrialRecord there = read_trial(to.string());
                    keep = !there.damaged && (there.ok() || !r.ok());
                } catch (const std::exception&) {
                }
                if (keep) continue;
            }
            // The temporary's name ends in .partial: no reader takes it for a trial.
            troupe::copy_folder_atomically(from, to, trials_dir / (from.filename().string() + ".merging.partial"));
            ++copied;
        }
    std::fprintf(stderr, "troupe-run: merged %d trial folders from %zu result folders into %s\n", copied, dirs.size(), out.c_str());
    write_outputs(out, "Merged results", nullptr, {}, plots);
    if (left_out > 0) {
        std::fprintf(stderr, "troupe-run: merge: %d damaged trial folders left out (run their experiment again to redo them)\n", left_out);
        return troupe::kExitFailure;
    }
    return troupe::kExitOk;
}

}  // namespace

// main's body; main below runs it inside run_main (common/main_guard.hpp).
static int program_main(int argc, char** argv) {
    CLI::App app{"troupe-run: runs troupe trials and experiments and summarises their results (docs/EXPERIMENTS.md)"};
    app.require_subcommand(1);
    bool no_plots = false;
    app.add_flag("--no-plots", no_plots, "Do not draw the figures");

    auto* trial = app.add_subcommand("trial", "Run one trial: a troupe-server and its troupe-robot processes, or in process");
    TrialSpec spec;
    std::string trial_out, url = "udpm://239.255.76.67:7667?ttl=0", engine = "lcm";
    const auto engines = CLI::IsMember(kEngines);
    double timeout_s = 900;
    trial->add_option("world", spec.world, "World file (YAML; or a Stage .world: docs/STAGE.md)")->required()->check(CLI::ExistingFile);
    trial->add_option("--algorithm", spec.algorithm, "One of the controllers' algorithms")->required()
        ->check(CLI::Validator(
            [](std::string& v) {
                return troupe::client::find_algorithm(v) ? std::string()
                                                         : "unknown algorithm '" + v + "' (expected " + troupe::client::algorithm_names_text() + ")";
            },
            "ALGORITHM"));
    trial->add_option("--engine", engine, "lcm: server and robot processes over LCM; inprocess: the same trial in this process")
        ->capture_default_str()->check(engines);
    trial->add_option("--seed", spec.seed, "Trial seed")->required();
    trial->add_option("--robots", spec.robots, "N robots on the start line instead of the world's (0: the world's)");
    trial->add_option("--params", spec.params, "Controller parameter file")->check(CLI::ExistingFile);
    trial->add_option("--time-limit-s", spec.time_limit_s, "Override the world's time limit (0: keep it)");
    trial->add_option("--out", trial_out, "Folder for results.json, trial.json and trial.log (default: results/trial-SEED)");
    trial->add_option("--lcm-url", url, "LCM URL for this trial")->capture_default_str();
    trial->add_option("--timeout-s", timeout_s, "Wall-clock limit for the trial")->capture_default_str();
    trial->add_option("--key", spec.key, "Resume key (set by 'experiment')");
    trial->add_option("--index", spec.index, "Position in the experiment (set by 'experiment')");
    trial->add_option("--trial-number", spec.trial, "Trial number in its cell (set by 'experiment')");
    trial->add_option("--world-name", spec.world_name, "Name of the world in summaries (default: the file's stem)");
    std::string events_file;
    trial->add_option("--events", events_file, "World events to add to the world's (a YAML file: events: [...]; docs/WORLDS.md)")
        ->check(CLI::ExistingFile);
    trial->add_option("--condition", spec.condition, "Name of the trial's condition in summaries (set by 'experiment')");
    std::vector<std::string> settings;
    trial->add_option("--set", settings, "KEY=VALUE: a world key (troupe-server --world-keys) or controller parameter key "
                                          "(troupe-robot --param-keys) set for this trial; repeatable")
        ->take_all()->allow_extra_args(false);
    trial->add_option("--reading", spec.reading, "Name of the trial's reading in summaries (set by 'experiment')");
    trial->add_option("--layout", spec.layout, "Shuffle the world's puck grid with this pucks.shuffle_seed instead of its own")
        ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 53));
    std::string launcher;
    std::vector<std::string> hosts;
    const char* launcher_help = "Start each robot process through this shell command template: {command} is the troupe-robot "
                                "command line, {host} a host of --hosts (e.g. 'ssh {host} {command}'; docs/DISTRIBUTED.md)";
    trial->add_option("--launcher", launcher, launcher_help);
    trial->add_option("--hosts", hosts, "Hosts for {host}, comma-separated: robot process k runs on host k mod their number")
        ->delimiter(',');
    int threads = 0;
    const char* threads_help = "Threads that sense the robots (any number gives the same trial bit for bit). 0: in process "
                               "the machine's cores, over LCM 1 for troupe-server (the robots' processes want the others)";
    trial->add_option("--threads", threads, threads_help)->capture_default_str()->check(CLI::Range(0, 1024));
    int spin_us = 0;
    const char* spin_help = "Over LCM: troupe-server waits for each round's commands this long without sleeping, then sleeps "
                            "(troupe-server --spin-us; the same trial, faster on a machine it has to itself)";
    trial->add_option("--spin-us", spin_us, spin_help)->capture_default_str()->check(CLI::Range(0, 100000));
    bool record = false;
    trial->add_flag("--record", record, "Also write the trial's traffic to OUT/trial.lcmlog (an LCM event log; troupe-view --replay)");
    std::string record_format = "lcmlog";
    trial->add_option("--record-format", record_format,
                      "With --record: lcmlog (OUT/trial.lcmlog), compact (OUT/trial.tlog, about a tenth the size) or "
                      "resim (OUT/trial.trec: the trial's inputs, replayed by re-simulating; docs/VIEWER.md)")
        ->capture_default_str()->check(CLI::IsMember({"lcmlog", "compact", "resim"}));

    auto* experiment = app.add_subcommand("experiment", "Run every trial of an experiment file, resuming what is done");
    std::string file, shard_text, exp_out;
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    int port_base = 7700;
    experiment->add_option("file", file, "Experiment file (YAML)")->required()->check(CLI::ExistingFile);
    experiment->add_option("--jobs,-j", jobs, "Trials side by side (default: the core count)")->check(CLI::PositiveNumber);
    experiment->add_option("--engine", engine, "lcm: server and robot processes over LCM; inprocess: each trial in one process")
        ->capture_default_str()->check(engines);
    experiment->add_option("--shard", shard_text, "Run only shard K of N (K/N), e.g. for a job array");
    experiment->add_option("--out", exp_out, "Results folder (default: results/<experiment name>)");
    experiment->add_option("--timeout-s", timeout_s, "Wall-clock limit per trial")->capture_default_str();
    experiment->add_option("--port-base", port_base, "First LCM port; trial slot i uses port-base + 259 i and the 258 ports above it (its lanes)")->capture_default_str();
    experiment->add_flag("--record", record, "Write each trial's traffic to its folder's trial.lcmlog");
    experiment->add_option("--record-format", record_format,
                           "With --record: lcmlog (trial.lcmlog), compact (trial.tlog) or resim (trial.trec; docs/VIEWER.md)")
        ->capture_default_str()->check(CLI::IsMember({"lcmlog", "compact", "resim"}));
    experiment->add_option("--threads", threads, "Threads per trial (as for 'trial'). 0: 1 when --jobs > 1 (the trials "
                                                 "side by side take the cores), else as for 'trial'")
        ->capture_default_str()->check(CLI::Range(0, 1024));
    experiment->add_option("--spin-us", spin_us, std::string(spin_help) + "; each trial's server spins, so keep it for --jobs 1")
        ->capture_default_str()->check(CLI::Range(0, 100000));
    experiment->add_option("--launcher", launcher, std::string(launcher_help) + "; trials then run with ttl=1 outside a private network namespace");
    experiment->add_option("--hosts", hosts, "Hosts for {host}, comma-separated")->delimiter(',');

    app.add_subcommand("score", "Answer trial requests, one JSON object per line on stdin, with their scores on stdout, "
                                "in process (a tuner's worker; docs/TUNING.md)");

    app.add_subcommand("keys", "Print every world and controller parameter key with its range and default, and the algorithms with their keys, as JSON");

    auto* merge = app.add_subcommand("merge", "Combine result folders (e.g. shards) into one summary");
    std::vector<std::string> dirs;
    std::string merge_out;
    merge->add_option("dirs", dirs, "Result folders")->required()->check(CLI::ExistingDirectory);
    merge->add_option("--out", merge_out, "Folder for the merged results")->required();

    TROUPE_CLI_PARSE(app, argc, argv)
    // Results are not writable by others, whatever the umask (the secret stays owner-only).
    ::umask(::umask(0) | 022);
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    if (spin_us > 0 && engine != "lcm") {
        std::fprintf(stderr, "troupe-run: --spin-us is for --engine lcm: in process no one waits for a robot's command\n");
        return troupe::kExitUsage;
    }
    if (const std::string why = check_launcher(launcher, hosts); !why.empty()) {
        std::fprintf(stderr, "troupe-run: %s\n", why.c_str());
        return troupe::kExitUsage;
    }
    try {
        if (*trial) {
            if (spec.world_name.empty()) spec.world_name = fs::path(spec.world).stem().string();
            for (const std::string& text : settings) spec.settings.push_back(parse_setting(text));
            if (spec.key.empty()) spec.key = spec.world_name + "-" + spec.algorithm + "-s" + std::to_string(spec.seed);
            if (trial_out.empty()) trial_out = (fs::path("results") / ("trial-" + spec.key)).string();
            if (!events_file.empty()) {
                const YAML::Node n = troupe::load_config_file<std::runtime_error>(events_file, "events file");
                const YAML::Node list = n.IsMap() ? n["events"] : n;
                YAML::Emitter out;
                out << list;
                spec.events_yaml = out.c_str();
            }
            return cmd_trial(spec, trial_out, engine, url, timeout_s, record, launcher, hosts, record_format, threads, spin_us);
        }
        if (*experiment) {
            // The kernel binds send sockets to ports from its ephemeral range; one there takes a lane's port for good.
            int ephemeral_from = 32768;
            std::ifstream("/proc/sys/net/ipv4/ip_local_port_range") >> ephemeral_from;
            if (engine == "lcm" && port_base + jobs * troupe::kPortsPerTrial > ephemeral_from)
                std::fprintf(stderr, "troupe-run: warning: --port-base %d with %d slots reaches the kernel's ephemeral ports (%d and up): "
                                     "a lane may fail to bind; choose a lower --port-base (docs/PROTOCOL.md, \"Lanes\")\n",
                             port_base, jobs, ephemeral_from);
        }
        if (app.got_subcommand("keys")) {
            std::printf("%s\n", key_tables().dump(1).c_str());
            return troupe::kExitOk;
        }
        if (app.got_subcommand("score")) return serve_scores(std::cin, std::cout) > 0 ? troupe::kExitFailure : troupe::kExitOk;
        if (*experiment)
            return cmd_experiment(file, engine, jobs, shard_text, exp_out, timeout_s, !no_plots, port_base, record, record_format, launcher, hosts, threads, spin_us);
        return cmd_merge(dirs, merge_out, !no_plots);
    } catch (const std::bad_alloc&) {
        throw;  // run_main's to report
    } catch (const troupe::FileWriteError& e) {
        std::fprintf(stderr, "troupe-run: %s\n", e.what());
        return troupe::kExitFailure;
    } catch (const fs::filesystem_error& e) {
        std::fprintf(stderr, "troupe-run: %s\n", e.what());
        return troupe::kExitFailure;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "troupe-run: %s\n", e.what());
        return troupe::kExitUsage;
    }
}

int main(int argc, char** argv) {
    return troupe::run_main("troupe-run", [&] { return program_main(argc, argv); });
}
