#include "world_events.hpp"

#include "trial.hpp"

#include <algorithm>
#include <cmath>

namespace troupe {

namespace {

constexpr int kPlacementTries = 5000;
constexpr double kClearance_m = 0.02;      // kept between a placed body and its neighbours
constexpr double kStartLineSpacing_m = 0.45;

// Reading (docs/WORLDS.md, "Events"): a puck placed at random is kept a
// robot's diameter and its gripper's reach from every wall, far enough for a
// robot to come between the wall and the puck and close its paddles on it.
// Nearer, the gripper cannot reach it and a robot turns away from the wall
// first: the puck would stay out for good (3 of 5 env1 trials, every puck
// left out lying within 0.16 m of a wall, when pucks went anywhere free).
double graspable_margin(const Trial& trial) {
    // For the widest of the models that have a gripper (the study's robot alone: its own).
    double margin = 0.0;
    for (const RobotModel& m : trial.world().models())
        if (m.devices.gripper) margin = std::max(margin, 2 * m.body.radius_m + m.devices.gripper->reach_m);
    return margin > 0.0 ? margin : 2 * trial.world().robot_model.radius_m + trial.world().gripper.reach_m;
}

std::vector<int> select_pucks(const Simulation& sim, const WorldEvent& e) {
    std::vector<int> out;
    for (int p = 0; p < sim.puck_count(); ++p) {
        const PuckStatus s = sim.puck_status(p);
        if (s == PuckStatus::Home || s == PuckStatus::Removed) continue;
        if (e.pucks == PuckSet::One && p != e.puck) continue;
        if (e.pucks == PuckSet::Colour && sim.puck_colour(p) != e.colour) continue;
        out.push_back(p);
    }
    return out;
}

}  // namespace

WorldEvents::WorldEvents(std::vector<WorldEvent> events, std::uint64_t seed) : random_(seed, "world-events") {
    for (WorldEvent& e : events) schedule(std::move(e), 0);
}

void WorldEvents::schedule(WorldEvent event, std::int64_t next_step) {
    event.step = std::max(event.step, next_step);
    // After every pending event of the same step or earlier: one step's events apply in the order given.
    const auto at = std::upper_bound(pending_.begin(), pending_.end(), event.step,
                                     [](std::int64_t s, const WorldEvent& e) { return s < e.step; });
    pending_.insert(at, std::move(event));
}

std::span<const AppliedEvent> WorldEvents::applied_at(std::int64_t step) const {
    const auto first = std::find_if(applied_.begin(), applied_.end(), [&](const AppliedEvent& a) { return a.step == step; });
    const auto last = std::find_if(first, applied_.end(), [&](const AppliedEvent& a) { return a.step != step; });
    return {applied_.data() + (first - applied_.begin()), static_cast<std::size_t>(last - first)};
}

void WorldEvents::pre_step(Trial& trial) {
    const std::int64_t now = trial.step_index();
    std::size_t n = 0;
    while (n < pending_.size() && pending_[n].step <= now) ++n;
    if (n == 0) return;
    std::vector<WorldEvent> due(pending_.begin(), pending_.begin() + static_cast<long>(n));
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<long>(n));
    for (const WorldEvent& e : due) {
        AppliedEvent a = apply(trial, e);
        a.step = now;
        applied_.push_back(std::move(a));
    }
}

bool WorldEvents::random_free_pose(const Trial& trial, double radius_m, double wall_margin_m, Pose2& out) {
    const WorldDef& w = trial.world();
    const double margin = radius_m + kClearance_m;
    const double edge = std::max(margin, wall_margin_m);
    for (int k = 0; k < kPlacementTries; ++k) {
        const double x = random_.uniform(edge, w.arena.width_m - edge);
        const double y = random_.uniform(edge, w.arena.height_m - edge);
        const double yaw = random_.uniform(-kPi, kPi);
        if (w.in_a_home(x, y)) continue;
        if (!trial.sim().is_free({x, y}, margin)) continue;
        out = {x, y, yaw};
        return true;
    }
    return false;
}

bool WorldEvents::start_line_pose(const Trial& trial, double radius_m, Pose2& out) {
    const WorldDef& w = trial.world();
    if (w.robots.empty()) return false;
    // The line the world's first robot starts on: its x and heading, the middle of the robots' starts in y.
    const Pose2 first = w.robots.front().start;
    double lo = first.y_m, hi = first.y_m;
    for (const RobotDef& r : w.robots)
        if (r.start.x_m == first.x_m) lo = std::min(lo, r.start.y_m), hi = std::max(hi, r.start.y_m);
    const double mid = (lo + hi) / 2, r = radius_m;
    for (int k = 0; k < 2 * static_cast<int>(w.arena.height_m / kStartLineSpacing_m) + 2; ++k) {
        const double y = mid + kStartLineSpacing_m * ((k + 1) / 2) * (k % 2 ? 1.0 : -1.0);
        if (y < r || y > w.arena.height_m - r) continue;
        if (!trial.sim().is_free({first.x_m, y}, r + kClearance_m)) continue;
        out = {first.x_m, y, first.yaw_rad};
        return true;
    }
    return false;
}

AppliedEvent WorldEvents::apply(Trial& trial, const WorldEvent& e) {
    Simulation& sim = trial.sim();
    AppliedEvent a;
    a.event = e;
    auto no = [&](std::string why) {
        a.applied = false;
        a.outcome = std::move(why);
        return a;
    };
    switch (e.kind) {
        case EventKind::RobotFail: {
            a.robot = sim.robot_index(e.robot);
            if (a.robot < 0) return no("no robot named " + e.robot + " in the world");
            if (!sim.robot_enabled(a.robot)) return no(e.robot + " has failed already");
            const int held = sim.held_puck(a.robot);
            sim.set_robot_enabled(a.robot, false);
            a.outcome = e.robot + (e.mode == FailMode::Stop ? " stopped: motors off" : " killed: its process ends");
            if (e.mode == FailMode::Stop && held >= 0 && sim.drop_held_puck(a.robot)) {
                a.pucks.push_back(held);
                a.outcome += "; dropped puck " + std::to_string(held) +
                             (sim.puck_status(held) == PuckStatus::Home ? " (inside home: deposited)" : "");
            }
            failed_mode_[e.robot] = e.mode;
            break;
        }
        case EventKind::RobotRecover: {
            a.robot = sim.robot_index(e.robot);
            if (a.robot < 0) return no("no robot named " + e.robot + " in the world");
            if (sim.robot_enabled(a.robot)) return no(e.robot + " has not failed");
            sim.set_robot_enabled(a.robot, true);
            a.event.mode = failed_mode_[e.robot];  // the driver restarts a killed robot's process
            a.outcome = e.robot + " works again" + (a.event.mode == FailMode::Kill ? " (a new process)" : "");
            break;
        }
        case EventKind::RobotJoin: {
            if (sim.robot_index(e.robot) >= 0) return no(e.robot + " is in the world already");
            Pose2 pose = e.pose;
            const int model = trial.world().model_index(e.model);
            if (model < 0) return no("no robot model named " + e.model + " in the world");
            const double radius = trial.world().models()[static_cast<std::size_t>(model)].body.radius_m;
            if (e.placement == Placement::StartLine && !start_line_pose(trial, radius, pose)) return no("no free place on the start line");
            if (e.placement == Placement::Random && !random_free_pose(trial, radius, 0.0, pose))
                return no("no free place in the arena");
            a.robot = sim.add_robot({e.robot, pose, model});
            if (a.robot < 0) return no("the pose lies outside the arena");
            char where[96];
            std::snprintf(where, sizeof where, " joined at (%.2f, %.2f)", pose.x_m, pose.y_m);
            a.outcome = e.robot + where;
            break;
        }
        case EventKind::PuckMove: {
            a.pucks = select_pucks(sim, e);
            if (a.pucks.empty()) return no("no such puck out of home");
            for (int p : a.pucks) {
                Pose2 pose = e.pose;
                if (e.placement == Placement::Random && !random_free_pose(trial, trial.world().puck_model.radius_m, graspable_margin(trial), pose))
                    return no("no free place in the arena for puck " + std::to_string(p));
                if (!sim.set_puck_pose(p, pose)) return no("puck " + std::to_string(p) + " cannot go there");
            }
            a.outcome = "moved " + std::to_string(a.pucks.size()) + (a.pucks.size() == 1 ? " puck" : " pucks");
            break;
        }
        case EventKind::PuckAdd: {
            Pose2 pose = e.pose;
            if (e.placement == Placement::Random && !random_free_pose(trial, trial.world().puck_model.radius_m, graspable_margin(trial), pose))
                return no("no free place in the arena");
            const int p = sim.add_puck({pose.x_m, pose.y_m, e.colour});
            if (p < 0) return no("the pose lies outside the arena");
            a.pucks.push_back(p);
            a.outcome = "added " + std::string(name_of(e.colour)) + " puck " + std::to_string(p);
            break;
        }
        case EventKind::PuckRemove: {
            a.pucks = select_pucks(sim, e);
            if (a.pucks.empty()) return no("no such puck out of home");
            for (int p : a.pucks) sim.remove_puck(p);
            a.outcome = "removed " + std::to_string(a.pucks.size()) + (a.pucks.size() == 1 ? " puck" : " pucks");
            break;
        }
    }
    a.applied = true;
    return a;
}

}  // namespace troupe
