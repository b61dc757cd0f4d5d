#include "trial_stats.hpp"

#include "trial.hpp"

#include <algorithm>
#include <cmath>

namespace troupe {

namespace {
constexpr std::size_t kMaxBehaviours = 32;
const std::string kOtherBehaviours = "(other)";
}  // namespace

void TrialStats::start(const Trial& trial) {
    started_ = true;
    robots_.assign(static_cast<std::size_t>(trial.sim().robot_count()), {});
    runs_.assign(robots_.size(), {});
    const double dt = trial.world().time_step_s;
    for (double h : options_.horizons_s) {
        util_at_.push_back({h, std::nullopt});
        horizon_steps_.push_back(std::llround(h / dt));
    }
}

void TrialStats::note_gap(std::int64_t from, std::int64_t to) {
    if (to - from > longest_gap_steps_) {
        longest_gap_steps_ = to - from;
        longest_gap_from_ = from;
    }
}

void TrialStats::post_step(Trial& trial, const StepEvents& events) {
    if (!started_) start(trial);
    // Robots that joined during the trial.
    robots_.resize(static_cast<std::size_t>(trial.sim().robot_count()));
    runs_.resize(robots_.size());
    for (std::size_t i = 0; i < robots_.size(); ++i) {
        RobotTally& robot = robots_[i];
        Run& run = runs_[i];
        const std::string& name = trial.behaviour(static_cast<int>(i));
        if (name.empty()) {
            run = {};
            continue;
        }
        ++robot.steps_reported;
        if (run.tally == nullptr || *run.name != name) {
            // However many names a robot reports, the record keeps at most kMaxBehaviours of them.
            const bool known = robot.behaviours.count(name) > 0;
            const std::string& key = known || robot.behaviours.size() < kMaxBehaviours ? name : kOtherBehaviours;
            const auto at = robot.behaviours.try_emplace(key).first;
            run = {&at->first, &at->second, 0};
            ++run.tally->episodes;
        }
        ++run.tally->steps;
        run.tally->longest_steps = std::max(run.tally->longest_steps, ++run.length);
    }
    for (const GraspEvent& g : events.grasps) ++robots_[static_cast<std::size_t>(g.robot)].grasps;
    for (const ReleaseEvent& r : events.releases) {
        RobotTally& robot = robots_[static_cast<std::size_t>(r.robot)];
        if (r.home) ++robot.deposits;
        else ++robot.drops_outside_home;
    }
    for (const DetachEvent& d : events.detaches) ++robots_[static_cast<std::size_t>(d.robot)].detaches;
    for (const Deposit& d : events.deposits) {
        note_gap(last_deposit_step_, d.step);
        last_deposit_step_ = d.step;
    }
    const std::int64_t now = trial.step_index();
    for (std::size_t h = 0; h < horizon_steps_.size(); ++h)
        if (horizon_steps_[h] == now) util_at_[h].util_final = trial.sim().metric().util_final();
}

void TrialStats::finished(Trial& trial) {
    if (!started_) start(trial);
    robots_.resize(static_cast<std::size_t>(trial.sim().robot_count()));
    const SequentialUtility& metric = trial.sim().metric();
    if (!metric.all_home()) note_gap(last_deposit_step_, trial.step_index());
    // Done early: Util can no longer change, so it holds at every later horizon.
    if (trial.end_reason() == TrialEnd::AllPucksHome)
        for (std::size_t h = 0; h < util_at_.size(); ++h)
            if (!util_at_[h].util_final && horizon_steps_[h] >= trial.step_index()) util_at_[h].util_final = metric.util_final();
}

bool TrialStats::stalled(double time_step_s) const {
    return static_cast<double>(longest_gap_steps_) * time_step_s >= options_.stall_flag_s;
}

}  // namespace troupe
