// Applies a trial's world events (server/core/world_event.hpp) at the start
// of their steps: the pre_step hook of every Trial, after TrialStats. Robots
// fail, recover and join; pucks are moved, added and removed. What needs a
// process (a robot process killed, started, restarted) is the driver's: it
// reads Trial::events_applied_now() after each step and acts on it.
//
// Random placements draw from the trial's "world-events" stream, so the same
// seed and the same events give the same trial.
#pragma once

#include "rng.hpp"
#include "trial_hooks.hpp"
#include "world_event.hpp"

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace troupe {

// What applying one event did.
struct AppliedEvent {
    WorldEvent event;
    std::int64_t step = 0;    // the step it was applied at
    bool applied = false;     // false: it could not be (see outcome)
    std::string outcome;      // what it did, or why not
    int robot = -1;           // the robot concerned (index), or -1
    std::vector<int> pucks;   // the pucks concerned (indices)
};

class WorldEvents final : public TrialHook {
public:
    WorldEvents(std::vector<WorldEvent> events, std::uint64_t seed);

    // An event to apply at its step, or at the next step when that has passed.
    void schedule(WorldEvent event, std::int64_t next_step);
    void pre_step(Trial& trial) override;

    const std::vector<AppliedEvent>& applied() const { return applied_; }
    // Those applied at the start of the trial's current step.
    std::span<const AppliedEvent> applied_at(std::int64_t step) const;

private:
    AppliedEvent apply(Trial& trial, const WorldEvent& e);
    // A uniformly random pose outside home, clear of every body, at least wall_margin_m from the arena's walls.
    bool random_free_pose(const Trial& trial, double radius_m, double wall_margin_m, Pose2& out);
    bool start_line_pose(const Trial& trial, double radius_m, Pose2& out);  // for a body of that radius

    std::vector<WorldEvent> pending_;  // sorted by step; events of one step in the order given
    std::vector<AppliedEvent> applied_;
    std::map<std::string, FailMode> failed_mode_;  // how each failed robot failed (by name: a lookup, never iterated)
    Stream random_;
};

}  // namespace troupe
