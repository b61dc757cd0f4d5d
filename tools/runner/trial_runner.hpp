// Runs one trial to its end and always cleans up after it. Two engines give
// the same trial: "lcm", a troupe-server and its robot processes over real
// LCM (the default, the system under study), and "inprocess", the same
// world and controllers in this process (troupe::InProcessTrial), much
// faster. Writes DIR/results.json (the trial's), DIR/trial.json (what ran,
// with which engine, and how it ended), DIR/trial.log, and with record
// DIR/trial.lcmlog: an LCM event log of the trial (over LCM: everything the
// server sent and received, with a world snapshot every step and every
// robot's STATE; in process: the same channels, stamped with simulated time).
#pragma once

#include "experiment.hpp"
#include "params.hpp"
#include "world_def.hpp"

#include <atomic>
#include <string>

namespace troupe::run {

// The engines, one list for the command line, the docs and the checks.
inline const std::vector<std::string> kEngines{"lcm", "inprocess"};

struct RunOptions {
    std::string engine = "lcm";
    std::string bin_dir;     // lcm: where troupe-server and troupe-robot are
    std::string lcm_url;     // lcm: the trial's LCM URL
    double timeout_s = 900;  // wall-clock limit for the whole trial
    bool record = false;     // write the trial's traffic to DIR/trial.lcmlog (lcm-logger's format)
    // lcm: how robot processes start elsewhere. A shell command template with
    // {command} (the troupe-robot command line, quoted for a shell) and {host}
    // (robot process k runs on hosts[k % hosts.size()]); "" = here, directly.
    // E.g. "ssh {host} {command}", "srun -N1 -n1 -w {host} {command}".
    std::string launcher;
    std::vector<std::string> hosts;
    // With record: "lcmlog" (DIR/trial.lcmlog, lcm-logger's format), "compact" (DIR/trial.tlog,
    // about a tenth the size: common/compact_log.hpp; troupe-view export makes an LCM log of it)
    // or "resim" (DIR/trial.trec: the trial's inputs, its messages made again by re-simulating
    // it: common/resim_format.hpp; over LCM troupe-server records them, in lock-step).
    std::string record_format = "lcmlog";
    // Threads that sense the robots (Simulation::set_threads): in process the trial's own;
    // over LCM troupe-server's --threads. 0: the machine's cores in process, 1 over LCM
    // (where the robots' processes want the other cores).
    int threads = 0;
    // Over LCM: troupe-server's --spin-us (0: it sleeps at once while it waits for commands).
    int spin_us = 0;
};

// What the launcher template runs: the template with {host} and {command}
// replaced (each argument of the command quoted for a POSIX shell).
std::string launch_command(const std::string& launcher, const std::string& host, const std::vector<std::string>& command);
// "" when the template can be used with these hosts, else why not.
std::string check_launcher(const std::string& launcher, const std::vector<std::string>& hosts);

// The log a recorded trial leaves beside its results.
inline const char* kTrialLogFile = "trial.lcmlog";
inline const char* kTrialCompactLogFile = "trial.tlog";
inline const char* kTrialResimLogFile = "trial.trec";
inline const char* trial_log_file(const RunOptions& opt) {
    return opt.record_format == "compact" ? kTrialCompactLogFile : opt.record_format == "resim" ? kTrialResimLogFile : kTrialLogFile;
}
// The trial's fresh secret, readable by its owner only, in the trial folder while a trial
// through a launcher runs; other trials over LCM keep theirs in memory only.
inline const char* kTrialSecretFile = "secret";

// While a trial runs, the simulated time it has reached, for the experiment's progress line:
// {"sim_time_s": S}, rewritten about twice a second and removed when the trial ends.
inline const char* kTrialProgressFile = "progress.json";
// The simulated time a running trial's folder says it has reached; 0 when it says nothing yet.
double read_trial_progress_s(const std::string& dir);

struct TrialOutcome {
    bool ok = false;
    std::string reason;  // why it failed; "" when ok
};

// stop: set by a signal handler; the trial is then ended and reported failed.
TrialOutcome run_trial(const TrialSpec& spec, const std::string& dir, const RunOptions& options,
                       const std::atomic<bool>& stop);

// Writes DIR/trial.json for a trial that could not even report for itself
// (its process died or could not start), so it is counted as failed.
void record_failed_trial(const TrialSpec& spec, const std::string& dir, const std::string& engine, const std::string& reason);

// The world file the trial uses: the spec's own, or (with robots or a time
// limit overridden) a copy written into dir. Robots named robot0..N-1 line up
// along the world's start line.
// The reading's world keys and the layout's shuffle seed are set in that copy too.
std::string prepare_world(const TrialSpec& spec, const std::string& dir, std::vector<std::string>& robot_names);
// The parameter file the trial's robots use: the spec's own, or (with the
// reading's parameter keys set) a copy written into dir as params.yaml.
std::string prepare_params(const TrialSpec& spec, const std::string& dir);
// Those copies' text, without writing them: "" when the spec's own file is used as it is.
std::string world_as_run(const TrialSpec& spec, std::vector<std::string>& robot_names);
std::string params_as_run(const TrialSpec& spec);
// The world and parameters the trial runs with, loaded from that text (or the
// spec's own files); throws the loaders' errors, naming file, line and key.
WorldDef world_of(const TrialSpec& spec, std::vector<std::string>& robot_names);
client::ControllerParams params_of(const TrialSpec& spec);

}  // namespace troupe::run
