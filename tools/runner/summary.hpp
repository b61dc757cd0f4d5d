// From finished trial folders to what a researcher reads: one record per
// trial (trials.csv) and, per cell (world x algorithm x params x team size),
// how many trials were done, truncated or failed, Util_Final's mean and sample
// standard deviation, Util at fixed horizons, and the trials flagged for a
// long interval without a deposit (summary.csv, summary.md).
#pragma once

#include "experiment.hpp"

#include <map>
#include <string>
#include <vector>

namespace troupe::run {

struct TrialRecord {
    std::string key, world_name, algorithm, params;  // params: file name, or "default"
    std::string condition;       // the experiment's condition; "" when it names none
    std::string reading;         // the experiment's reading; "" when it names none
    std::string layout;          // "shuffle<N>", or "" for the world's own
    std::size_t index = 0;
    int trial = 0;
    unsigned long long seed = 0;
    int robots = 0;
    std::string engine;          // "lcm" or "inprocess"
    std::string run_status;      // trial.json: "ok" (the trial ran and reported) or "failed"
    std::string outcome;         // results.json status: "done", "truncated", "ended", "interrupted"; "" when none
    std::string reason;          // why it failed
    double util_final = 0;
    std::map<double, double> util_at;  // horizon (s) -> Util_Final there, for the horizons the trial reached
    int home[3] = {0, 0, 0}, total[3] = {0, 0, 0};
    int pucks_home = 0;
    double last_deposit_s = -1;  // simulated time of the last deposit; -1: none
    double longest_gap_s = 0;    // the longest interval without a deposit while pucks remained
    bool stalled = false;        // that interval reached the flag (1800 s)
    int out_of_order = 0;        // deposits made while an earlier colour still had pucks out
    int grasps = 0, drops_outside_home = 0;  // summed over the robots
    long steps = 0;
    double sim_time_s = 0, wall_time_s = 0;
    std::string dir;             // the trial's folder
    bool damaged = false;        // trial.json said ok but results.json is missing, cut short or incomplete (then failed)

    bool ok() const { return run_status == "ok"; }
    // trials.csv's status: "failed", or the outcome.
    std::string status() const { return ok() ? outcome : "failed"; }
};

// Reads DIR/trial.json and DIR/results.json. A trial whose trial.json says ok
// but whose results.json is missing, does not parse or lacks a key every
// results file holds is read as failed and damaged, with the reason.
TrialRecord read_trial(const std::string& dir);
// Every trial folder below root/trials (kept as *.failed too), in index order.
std::vector<TrialRecord> read_trials(const std::string& root);

struct CellSummary {
    std::string world_name, algorithm, params;
    int robots = 0;  // team size
    std::string condition, reading, layout;
    int expected = 0, ok = 0, failed = 0;
    int done = 0, truncated = 0;  // of the ok trials: every puck home, or the time limit reached
    int stalled = 0;              // ok trials flagged for a long interval without a deposit
    double util_mean = 0, util_sd = 0, pucks_home_mean = 0, last_deposit_s_mean = 0, out_of_order_mean = 0;
    double finish_s_mean = -1;    // simulated time to the end of the done trials; -1: none done
    std::map<double, double> util_at_mean;  // horizon (s) -> mean Util_Final there
};

// One summary per cell, in the order cells first appear in records. expected
// maps a cell_name() to its trial count (absent: count the records).
std::vector<CellSummary> summarise(const std::vector<TrialRecord>& records, const std::map<std::string, int>& expected);

std::string trials_csv(const std::vector<TrialRecord>& records);
std::string summary_csv(const std::vector<CellSummary>& cells);
std::string summary_markdown(const std::string& title, const std::vector<CellSummary>& cells,
                             const std::vector<TrialRecord>& records, const std::vector<std::string>& figures);
// The table printed at the end of a run.
std::string summary_table(const std::vector<CellSummary>& cells);

}  // namespace troupe::run
