// One trial of the experiment: the Simulation, the commands of its robots,
// the hooks that watch or change it, and the record of what happened.
//
// The LCM server, the in-process engine, the benchmarks and the tests all
// run trials through this class, so a trial is the same whoever drives it.
// Like the core it knows nothing of LCM, YAML, files or the command line:
// commands come from whoever drives the trial (robot processes over LCM, or
// controllers in the same process), with the name of the behaviour that
// produced each one, for the record.
//
// The tick order, here and nowhere else (docs/ARCHITECTURE.md):
//   start()       pre_step hooks for step 0 (the built-in WorldEvents first,
//                 after TrialStats); the readings of step 0 are final.
//   then, for each step k while !finished():
//     the driver reads readings(i) and calls set_command(i, ...) per robot;
//     step():  1. the Simulation steps k -> k+1 (actuate, physics, metric,
//                 clock, sense; see simulation.hpp);
//              2. post_step hooks see the step's events (world events applied
//                 at its start, grasps, releases, deposits, detaches), the
//                 built-in TrialStats first;
//              3. if the trial is over: finished hooks, once;
//                 else pre_step hooks for step k+1 (a hook that changes the
//                 world re-senses it, so the readings of k+1 show the change).
//   end(reason) ends the trial from outside (supervisor, signal): finished
//   hooks run then.
#pragma once

#include "simulation.hpp"
#include "trial_hooks.hpp"
#include "trial_stats.hpp"
#include "world_events.hpp"

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace troupe {

enum class TrialEnd : std::uint8_t {
    Running = 0,
    AllPucksHome,  // the task is done
    TimeLimit,     // the safety net: the trial is truncated
    Supervisor,    // ended on request (supervisor END_TRIAL)
    Interrupted,   // stopped from outside before it could end (a signal)
    NoRobots,      // stopped before it could end: every robot gone, none back within the wait for robots
};

// Where robots and pucks share one space of names (the supervisor's SET_POSE, a
// re-simulation recording's moves), a puck is "puck:<index>" (decimal digits only).
std::string puck_object_name(int puck);
// The index a "puck:" name gives, -1 when its digits are missing or malformed ("puck:3a",
// "puck: 3", "puck:-1"); nullopt for a name without that prefix (a robot's).
std::optional<int> puck_of_object_name(std::string_view object);

// "running", "all_pucks_home", "time_limit", "supervisor", "signal", "no_robots".
std::string_view name_of(TrialEnd end);
// What the trial's outcome is called in results.json and trials.csv:
// "running", "done", "truncated", "ended", "interrupted".
std::string_view status_of(TrialEnd end);

class Trial {
public:
    Trial(const WorldDef& world, std::uint64_t seed, TrialOptions options = {});
    Trial(const Trial&) = delete;
    Trial& operator=(const Trial&) = delete;

    // Hooks are called in the order they were added, after the built-in
    // TrialStats; the trial does not own them. Add them before start().
    void add_hook(TrialHook& hook);
    // Sees every set_command, note_detach, schedule and end from now on (not owned).
    void observe_inputs(TrialInputObserver& observer) { input_observers_.push_back(&observer); }
    void start();

    // The command holds until the next call; behaviour names the behaviour
    // that produced it ("" when the driver does not say). Returns true when
    // the command was clamped (see Simulation::set_command).
    bool set_command(int robot, const RobotCommand& command, std::string_view behaviour = {});
    // The robot stopped answering (detached, failed): its motors stop, its
    // behaviour is no longer reported, and the step's events say why.
    void note_detach(int robot, std::string_view reason);

    void step();
    void end(TrialEnd reason);

    // A world event to apply at its step (at the next step when that has passed):
    // from the supervisor, or added before start().
    void schedule(WorldEvent event);
    // A robot or puck moved at once, from outside (Simulation::set_robot_pose, set_puck_pose):
    // false, and nothing changed or observed, for no such one or a pose it cannot take.
    bool move_robot(int robot, const Pose2& pose);
    bool move_puck(int puck, const Pose2& pose);
    // The world events applied at the start of the current step: what a driver
    // acts on (a robot process to kill, start or restart) before handing out its readings.
    std::span<const AppliedEvent> events_applied_now() const { return events_.applied_at(step_index()); }
    const std::vector<AppliedEvent>& events_applied() const { return events_.applied(); }

    bool finished() const { return end_ != TrialEnd::Running; }
    TrialEnd end_reason() const { return end_; }
    std::int64_t step_index() const { return sim_.step_index(); }
    // What the robot reported with its command; "failed" while it has failed; "" when it said nothing.
    const std::string& behaviour(int robot) const;

    Simulation& sim() { return sim_; }
    const Simulation& sim() const { return sim_; }
    const WorldDef& world() const { return sim_.world(); }
    std::uint64_t seed() const { return seed_; }
    const TrialStats& stats() const { return stats_; }

private:
    void run_finished_hooks();

    Simulation sim_;
    std::uint64_t seed_;
    TrialStats stats_;
    WorldEvents events_;
    std::vector<TrialHook*> hooks_;
    std::vector<TrialInputObserver*> input_observers_;
    std::vector<std::string> behaviours_;
    StepEvents step_events_;
    TrialEnd end_ = TrialEnd::Running;
    bool started_ = false;
    bool finished_hooks_run_ = false;
};

}  // namespace troupe
