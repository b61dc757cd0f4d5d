// Runs one trial: a troupe-server and its robot processes, to the end, with a
// wall-clock timeout, and always cleans up every process it started. Writes
// DIR/results.json (the server's), DIR/trial.json (what ran and how it ended)
// and DIR/trial.log (every process's output).
#pragma once

#include "experiment.hpp"

#include <atomic>
#include <string>

namespace troupe::run {

struct TrialOptions {
    std::string bin_dir;     // where troupe-server and troupe-robot are
    std::string lcm_url;
    double timeout_s = 900;  // wall-clock limit for the whole trial
};

struct TrialOutcome {
    bool ok = false;
    std::string reason;  // why it failed; "" when ok
};

// stop: set by a signal handler; the trial is then ended and reported failed.
TrialOutcome run_trial(const TrialSpec& spec, const std::string& dir, const TrialOptions& options,
                       const std::atomic<bool>& stop);

// The world file the trial uses: the spec's own, or (with robots or a time
// limit overridden) a copy written into dir. Robots named robot0..N-1 line up
// along the world's start line.
std::string prepare_world(const TrialSpec& spec, const std::string& dir, std::vector<std::string>& robot_names);

}  // namespace troupe::run
