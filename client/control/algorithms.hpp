// The foraging algorithms: what an algorithm is to the controller, and the
// one table of them.
//
// An algorithm is a behaviour network plus the per-step state that fills the
// network's own columns (Algorithm), described by an AlgorithmDef: its name,
// its parameter keys with their defaults, its network, the named values it
// reports in robot_state_t, and how to make one. Each lives in one file,
// algorithms/<name>.cpp; the table in algorithms.cpp lists them, one row each,
// and troupe-robot (--algorithm, --algorithms), the parameter-file loader,
// `troupe-run keys`, the docs and the Python tools all read that table
// (docs/CONTROLLERS.md, "Adding an algorithm").
//
// Every network's first columns are the five activation conditions, then
// gripper_idle (base_columns()), then the algorithm's own.
#pragma once

#include "conditions.hpp"
#include "network.hpp"
#include "param_keys.hpp"
#include "params.hpp"
#include "rng.hpp"

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace troupe::client {

class Algorithm;

struct AlgorithmDef {
    std::string_view name;     // "timer": --algorithm, experiment files, results; every key is "<name>.<...>"
    std::string_view title;    // "Timer-based": the column head of reports
    std::string_view summary;  // one line: what it does (--algorithms, troupe-run keys)
    std::span<const ParamKey> keys;            // its parameter keys (none for Standard)
    std::span<const std::string_view> values;  // the names of the values it reports in robot_state_t, in order
    const BehaviourNetwork& (*network)();
    std::unique_ptr<Algorithm> (*make)(const ControllerParams&);
};

class Algorithm {
public:
    explicit Algorithm(const AlgorithmDef& def) : def_(def) {}
    virtual ~Algorithm() = default;
    Algorithm(const Algorithm&) = delete;
    Algorithm& operator=(const Algorithm&) = delete;

    const AlgorithmDef& definition() const { return def_; }
    std::string name() const { return std::string(def_.name); }
    const BehaviourNetwork& network() const { return def_.network(); }

    // Called once at the start of every step, after the conditions are sensed
    // and before any column is read.
    virtual void begin_step(Stream&, const Conditions&) {}
    // Values for every column of network(), given this step's conditions.
    virtual std::vector<bool> column_values(const Conditions& c, std::optional<PuckColour> carried) const;
    // Called when the network chose row (not when a running behaviour kept control).
    virtual void on_selected(int, const Conditions&) {}
    // Called once at the end of every step, with the colour of the puck believed held.
    virtual void end_step(std::optional<PuckColour>) {}
    // This step's values, one per definition().values, in that order (out has that size).
    virtual void report(std::span<double>) const {}

private:
    const AlgorithmDef& def_;
};

// The five conditions and gripper_idle, in column order.
std::vector<std::string> base_columns();
// troupe's first rows of every network: the gripper states the study's tables
// leave undefined. rest: one 'X' per column of the algorithm's own.
void add_uncovered_rows(BehaviourNetwork& n, const std::string& rest);

// The table, in its order (that of --algorithms, the docs and the reports).
std::span<const AlgorithmDef* const> algorithm_table();
// The algorithm of that name, or nullptr.
const AlgorithmDef* find_algorithm(std::string_view name);
std::vector<std::string> algorithm_names();
// The names as one phrase, "a, b or c" (for messages).
std::string algorithm_names_text();
// Throws std::invalid_argument naming the algorithms when name is none of them.
std::unique_ptr<Algorithm> make_algorithm(const std::string& name, const ControllerParams& params);
// Every algorithm with its keys (defaults, ranges) and reported values, as text (troupe-robot --algorithms).
std::string algorithms_text();

}  // namespace troupe::client

// A parameter key of an algorithm, for its keys table: the value lives in
// ControllerParams::algorithm under path, and is default_value until a
// parameter file sets it. The algorithm reads it (key.get(params)) when made.
#define TROUPE_ALGORITHM_KEY(path, unit, lo, hi, integer, default_value, meaning)                                  \
    ::troupe::client::ParamKey {                                                                                    \
        path, unit, lo, hi, integer,                                                                                \
            [](const ::troupe::client::ControllerParams& p) { return p.algorithm.get(path, default_value); },      \
            [](::troupe::client::ControllerParams& p, double v) { p.algorithm.set(path, v); }, meaning              \
    }
