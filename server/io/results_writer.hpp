// A trial's results file (JSON; every key in docs/PROTOCOL.md): what ran, how
// it ended, the metric, every deposit, and the record that explains the
// trial (per robot and per puck). The same function writes it for a trial
// served over LCM and for one run in process, so the two can be compared.
#pragma once

#include "duration_histogram.hpp"
#include "trial.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>

namespace troupe {

struct TrialInfo {
    std::string world_file;
    std::string world_hash;   // FNV-1a 64 of the world file's bytes, hex
    std::string mode;         // "lockstep", "realtime" or "inprocess"
    double wall_time_s = 0.0;           // from start to the end
    double stepping_wall_time_s = 0.0;  // from the first step to the end (no attach wait)
    std::map<std::string, std::int64_t> counters;  // the server's: rejected messages by kind, detaches, ...
    std::map<std::string, DurationHistogram> round_times_us;  // troupe-server --round-times: by phase of a round (none: left out)
};

// The results as a JSON document, and as the file's text.
nlohmann::json results_document(const Trial& trial, const TrialInfo& info);
std::string results_json(const Trial& trial, const TrialInfo& info);

// The world file's digest as results.json records it ("" when it cannot be read).
std::string world_file_hash(const std::string& path);

}  // namespace troupe
