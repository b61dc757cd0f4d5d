// From finished trial folders to what a researcher reads: one record per
// trial (trials.csv) and mean +- standard deviation per environment x
// algorithm (summary.csv, summary.md).
#pragma once

#include "experiment.hpp"

#include <map>
#include <string>
#include <vector>

namespace troupe::run {

struct TrialRecord {
    std::string key, world_name, algorithm, params;  // params: file name, or "default"
    std::size_t index = 0;
    int trial = 0;
    unsigned long long seed = 0;
    int robots = 0;
    std::string status, reason;  // "ok" or "failed"
    double util_final = 0;
    int home[3] = {0, 0, 0}, total[3] = {0, 0, 0};
    int pucks_home = 0;
    double last_deposit_s = -1;  // simulated time of the last deposit; -1: none
    int out_of_order = 0;        // deposits made while an earlier colour still had pucks out
    long steps = 0;
    double sim_time_s = 0, wall_time_s = 0;
    std::string dir;             // the trial's folder
};

// Reads DIR/trial.json and DIR/results.json (when present).
TrialRecord read_trial(const std::string& dir);
// Every trial folder below root/trials (kept as *.failed too), in index order.
std::vector<TrialRecord> read_trials(const std::string& root);

struct CellSummary {
    std::string world_name, algorithm, params;
    int robots = 0;  // team size
    int expected = 0, ok = 0, failed = 0;
    double util_mean = 0, util_sd = 0, pucks_home_mean = 0, last_deposit_s_mean = 0, out_of_order_mean = 0;
};

// One summary per cell (world, algorithm, params, team size), in the order
// cells first appear in records. expected maps a cell_name() to its trial
// count (absent: count the records).
std::vector<CellSummary> summarise(const std::vector<TrialRecord>& records, const std::map<std::string, int>& expected);

std::string trials_csv(const std::vector<TrialRecord>& records);
std::string summary_csv(const std::vector<CellSummary>& cells);
std::string summary_markdown(const std::string& title, const std::vector<CellSummary>& cells,
                             const std::vector<TrialRecord>& records, const std::vector<std::string>& figures);
// The table printed at the end of a run.
std::string summary_table(const std::vector<CellSummary>& cells);

}  // namespace troupe::run
