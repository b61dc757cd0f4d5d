// Writes a trial's results file (JSON, schema in docs/PROTOCOL.md) atomically:
// to a temporary file beside the target, flushed, then renamed over it, so a
// reader never sees half a file and a crash never leaves a corrupt one.
#pragma once

#include "simulation.hpp"

#include <cstdint>
#include <map>
#include <string>

namespace troupe {

struct TrialInfo {
    std::uint64_t seed = 0;
    std::string world_file;
    std::string world_hash;   // FNV-1a 64 of the world file's bytes, hex
    std::string mode;         // "lockstep" or "realtime"
    bool complete = false;    // false when stopped by a signal before the trial ended
    std::string end_reason;   // "all_pucks_home", "time_limit", "signal", "supervisor"
    double wall_time_s = 0.0;           // from server start to the end
    double stepping_wall_time_s = 0.0;  // from the first step to the end (no attach wait)
    std::map<std::string, std::int64_t> counters;  // rejected messages by kind, detaches, ...
    std::map<std::string, std::int64_t> robot_detaches;  // per robot
};

std::string results_json(const Simulation& sim, const TrialInfo& info);

// Throws std::runtime_error naming the path when the file cannot be written.
void write_file_atomically(const std::string& path, const std::string& text);

std::string fnv1a64_hex_of_file(const std::string& path);

}  // namespace troupe
