// An experiment: worlds x algorithms x parameter files, trials per cell, a
// base seed; expanded into a list of trials in a fixed order, each with its
// own seed and a resume key. Pure data and functions: no processes, no I/O
// beyond reading the experiment file and hashing the files it names.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace troupe::run {

class ExperimentFileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

inline constexpr std::int64_t kMaxExperimentTrials = 1000000;  // trials an experiment file may expand to
inline constexpr std::size_t kMaxExperimentNameChars = 64;     // its name, and each condition's and reading's

// One way the world changes during a trial (another axis of the matrix):
// the experiment's own events plus the condition's, as the YAML list of
// `events:` (docs/WORLDS.md, "Events"), each marked source: experiment.
struct ConditionDef {
    std::string name;         // "" when the experiment names no conditions
    std::string events_yaml;  // "" for none
};

// One reading of the study's unstated details (another axis of the matrix):
// numeric world keys (troupe-server --world-keys) and controller parameter
// keys (troupe-robot --param-keys) set to other values for every trial of it.
struct Setting {
    std::string key;  // dotted, as in the file: "random_walk.forward_mps"
    double value = 0;
};
struct ReadingDef {
    std::string name;               // "" when the experiment names no readings
    std::vector<Setting> settings;  // in the file's order; none for the default reading
};
// Whether key is a world key (else a controller parameter key); it must be one of the two.
bool is_world_setting(const std::string& key);
// "" when key = value is a world or parameter key in its range, else why not.
std::string check_setting(const std::string& key, double value);
// Parses KEY=VALUE (troupe-run trial --set); throws std::invalid_argument naming what is wrong.
Setting parse_setting(const std::string& text);

// The puck layout of a trial: the world's own, or its grid with colours
// shuffled by another pucks.shuffle_seed.
inline constexpr std::int64_t kOwnLayout = -1;
std::string layout_name(std::int64_t layout);  // "" for the world's own, else "shuffle<N>"

struct ExperimentDef {
    std::string name;
    std::vector<std::string> worlds;      // paths (resolved against the experiment file's folder)
    std::vector<std::string> algorithms;  // standard, timer, probabilistic
    std::vector<std::string> params;      // controller parameter files; "" = the defaults
    int trials = 5;                       // per cell
    std::uint64_t base_seed = 1;
    std::vector<int> robots{0};           // team sizes: 0 = the world's own robots; N = N robots on the start line
    double time_limit_s = 0.0;            // 0 = the world's own
    std::vector<ConditionDef> conditions{ConditionDef{}};  // at least one
    std::vector<ReadingDef> readings{ReadingDef{}};        // at least one
    std::vector<std::int64_t> layouts{kOwnLayout};         // shuffle seeds; kOwnLayout = the world's
};

struct TrialSpec {
    std::size_t index = 0;   // position in the expanded order
    std::string world;       // path
    std::string world_name;  // file name without .yaml
    std::string algorithm;
    std::string params;      // path or ""
    int trial = 0;           // 0-based within the cell
    std::uint64_t seed = 0;
    int robots = 0;          // requested: 0 = the world's own
    int team_size = 0;       // robots that will run (the world's count when robots is 0)
    double time_limit_s = 0.0;
    std::string condition;   // "" when the experiment names none
    std::string events_yaml; // the condition's events (docs/WORLDS.md, "Events"); "" for none
    std::string reading;     // "" when the experiment names none
    std::vector<Setting> settings;  // the reading's world and parameter keys
    std::int64_t layout = kOwnLayout;
    std::string key;         // resume key: hex digest of everything that makes the trial
    // The cell as summaries name it: world/algorithm/params/team size[/condition][/reading][/layout].
    std::string cell() const;
};

ExperimentDef load_experiment_file(const std::string& path);
ExperimentDef load_experiment_text(const std::string& yaml_text, const std::string& name, const std::string& base_dir);

// Every trial, in world, algorithm, params, team size, condition, reading,
// layout, trial order. The seed of a trial depends only on the base seed, its
// world, algorithm, params, team size and trial number, and not on its
// condition, reading or layout (so these compare on the same draws); the key
// also on the condition's events, the reading's settings, the layout, the
// bytes of the world and parameter files and the troupe version.
std::vector<TrialSpec> expand(const ExperimentDef& experiment, const std::string& version);

// How many robots a world file places (0 when it names none).
int world_robot_count(const std::string& world_path);

// The summaries' name of a cell; params is a file name or "default".
std::string cell_name(const std::string& world, const std::string& algorithm, const std::string& params, int team_size,
                      const std::string& condition = "", const std::string& reading = "", const std::string& layout = "");

// Shard k of n (1-based k): the trials whose index % n == k - 1.
std::vector<TrialSpec> shard(const std::vector<TrialSpec>& trials, int k, int n);
// Parses "K/N"; throws std::invalid_argument with a clear message.
std::pair<int, int> parse_shard(const std::string& text);

}  // namespace troupe::run
