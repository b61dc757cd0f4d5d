// The record that explains a trial: per robot, the steps and episodes of
// each behaviour it reported, its grasps, its drops outside home and its
// deposits; for the trial, the longest interval without a deposit while pucks
// remained, and the sequential utility at fixed horizons (so that speed and
// order can be seen apart: SPEC section 6).
//
// It is the first hook of every Trial and sees exactly what any other hook
// sees. Behaviour names are whatever the robots report with their commands;
// nothing here knows the study's six.
#pragma once

#include "trial_hooks.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace troupe {

struct TrialOptions {
    std::vector<double> horizons_s{1800.0, 3600.0};  // Util_Final is also reported at these simulated times, seconds
    double stall_flag_s = 1800.0;  // an interval at least this long without a deposit while pucks remain flags the trial, seconds
};

struct BehaviourTally {
    std::int64_t steps = 0;          // steps this behaviour was active
    std::int64_t episodes = 0;       // maximal runs of consecutive steps with it
    std::int64_t longest_steps = 0;  // the longest such run
};

struct RobotTally {
    std::map<std::string, BehaviourTally> behaviours;  // by name, as reported with each command
    std::int64_t steps_reported = 0;  // steps for which the robot named its behaviour
    int grasps = 0;              // paddles that closed on a puck
    int drops_outside_home = 0;  // pucks released outside the home region
    int deposits = 0;            // pucks released inside it
    int detaches = 0;            // times the robot stopped answering
};

struct UtilAtHorizon {
    double horizon_s = 0.0;
    // Util_Final as it stood at the horizon; a trial done earlier keeps its
    // final value; empty when the trial ended (truncated, interrupted) before it.
    std::optional<double> util_final;
};

class TrialStats final : public TrialHook {
public:
    explicit TrialStats(TrialOptions options) : options_(std::move(options)) {}

    void post_step(Trial& trial, const StepEvents& events) override;
    void finished(Trial& trial) override;

    const TrialOptions& options() const { return options_; }
    const std::vector<RobotTally>& robots() const { return robots_; }
    const std::vector<UtilAtHorizon>& util_at() const { return util_at_; }

    // The longest interval without a deposit while pucks remained: from the
    // start or a deposit to the next deposit, or to the end of a trial that
    // left pucks out. Steps; 0 when there was none.
    std::int64_t longest_without_deposit_steps() const { return longest_gap_steps_; }
    std::int64_t longest_without_deposit_from_step() const { return longest_gap_from_; }
    // True when that interval reached options().stall_flag_s.
    bool stalled(double time_step_s) const;

private:
    struct Run {  // the behaviour running: its entry in robots_[i].behaviours (map nodes stay put)
        const std::string* name = nullptr;
        BehaviourTally* tally = nullptr;
        std::int64_t length = 0;
    };
    void start(const Trial& trial);
    void note_gap(std::int64_t from, std::int64_t to);

    TrialOptions options_;
    std::vector<RobotTally> robots_;
    std::vector<Run> runs_;
    std::vector<UtilAtHorizon> util_at_;
    std::vector<std::int64_t> horizon_steps_;
    bool started_ = false;
    std::int64_t last_deposit_step_ = 0;
    std::int64_t longest_gap_steps_ = 0;
    std::int64_t longest_gap_from_ = 0;
};

}  // namespace troupe
