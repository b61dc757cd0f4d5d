#include "results_writer.hpp"

#include "hash.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#ifndef TROUPE_VERSION
#define TROUPE_VERSION "unknown"
#endif

namespace troupe {

namespace {

using nlohmann::json;

json colours_of(const Simulation& sim) {
    const SequentialUtility& m = sim.metric();
    json colours = json::object();
    for (Colour c : kColours) {
        std::int64_t completed = -1;  // the step of the colour's last deposit, once all are home
        int seen = 0;
        for (const Deposit& d : sim.deposits())
            if (d.colour == c && ++seen == m.total(c)) completed = d.step;
        if (m.total(c) == 0) completed = 0;
        colours[std::string(name_of(c))] = {{"total", m.total(c)}, {"home", m.home(c)},
                                            {"completed_step", completed < 0 ? json(nullptr) : json(completed)}};
    }
    return colours;
}

json robots_of(const Trial& trial) {
    const Simulation& sim = trial.sim();
    const double dt = trial.world().time_step_s;
    json robots = json::array();
    const std::vector<RobotTally>& tallies = trial.stats().robots();
    const RobotTally none;  // before the first step (or a robot that joined this step), nothing is counted yet
    for (int i = 0; i < sim.robot_count(); ++i) {
        const Pose2 pose = sim.robot_pose(i);
        const RobotTally& t = static_cast<std::size_t>(i) < tallies.size() ? tallies[static_cast<std::size_t>(i)] : none;
        json behaviours = json::object();
        for (const auto& [name, b] : t.behaviours)
            behaviours[name] = {{"steps", b.steps}, {"episodes", b.episodes},
                                {"longest_s", static_cast<double>(b.longest_steps) * dt}};
        robots.push_back({{"name", trial.world().robots[static_cast<std::size_t>(i)].name},
                          {"model", sim.robot_model(i).name}, {"radius_m", sim.robot_model(i).body.radius_m},
                          {"x_m", pose.x_m}, {"y_m", pose.y_m}, {"yaw_rad", pose.yaw_rad},
                          {"carrying", sim.held_puck(i) >= 0 ? json(sim.held_puck(i)) : json(nullptr)},
                          {"steps_reported", t.steps_reported}, {"behaviours", behaviours},
                          {"grasps", t.grasps}, {"drops_outside_home", t.drops_outside_home},
                          {"deposits", t.deposits}, {"detaches", t.detaches}});
    }
    return robots;
}

json events_of(const Trial& trial) {
    const double dt = trial.world().time_step_s;
    json events = json::array();
    for (const AppliedEvent& a : trial.events_applied()) {
        const WorldEvent& e = a.event;
        json j = {{"step", a.step}, {"time_s", static_cast<double>(a.step) * dt}, {"event", name_of(e.kind)},
                  {"source", e.source}, {"applied", a.applied}, {"outcome", a.outcome}};
        if (!e.robot.empty()) j["robot"] = e.robot;
        if (e.kind == EventKind::RobotFail || e.kind == EventKind::RobotRecover) j["mode"] = name_of(e.mode);
        if (!a.pucks.empty()) j["pucks"] = a.pucks;
        events.push_back(j);
    }
    return events;
}

json pucks_of(const Trial& trial) {
    const Simulation& sim = trial.sim();
    json pucks = json::array();
    for (int p = 0; p < sim.puck_count(); ++p) {
        const Pose2 pose = sim.puck_pose(p);
        const int holder = sim.puck_holder(p);
        pucks.push_back({{"index", p}, {"colour", name_of(sim.puck_colour(p))}, {"status", name_of(sim.puck_status(p))},
                         {"x_m", pose.x_m}, {"y_m", pose.y_m},
                         {"held_by", holder >= 0 ? json(trial.world().robots[static_cast<std::size_t>(holder)].name) : json(nullptr)}});
    }
    return pucks;
}

// Movable objects where they started and where they are (docs/WORLDS.md "Obstacles, objects and homes").
json objects_of(const Simulation& sim) {
    json objects = json::array();
    for (int o = 0; o < sim.object_count(); ++o) {
        const Pose2 pose = sim.object_pose(o);
        const ObjectDef& def = sim.world().objects[static_cast<std::size_t>(o)];
        objects.push_back({{"index", o}, {"kind", sim.world().object_kinds[static_cast<std::size_t>(sim.object_kind(o))].name},
                           {"x_m", pose.x_m}, {"y_m", pose.y_m}, {"yaw_rad", pose.yaw_rad},
                           {"start", {{"x_m", def.start.x_m}, {"y_m", def.start.y_m}, {"yaw_rad", def.start.yaw_rad}}}});
    }
    return objects;
}

}  // namespace

json results_document(const Trial& trial, const TrialInfo& info) {
    const Simulation& sim = trial.sim();
    const SequentialUtility& m = sim.metric();
    const WorldDef& w = trial.world();
    const TrialStats& stats = trial.stats();

    json deposits = json::array();
    for (const Deposit& d : sim.deposits())
        deposits.push_back({{"step", d.step}, {"colour", name_of(d.colour)},
                            {"robot", w.robots[static_cast<std::size_t>(d.robot)].name}, {"puck", d.puck},
                            {"util_gain", d.util_gain}});
    json walls = json::array();
    for (const WallDef& wall : w.walls) walls.push_back({wall.from.x(), wall.from.y(), wall.to.x(), wall.to.y()});
    json util_at = json::array();
    for (const UtilAtHorizon& u : stats.util_at())
        util_at.push_back({{"horizon_s", u.horizon_s}, {"util_final", u.util_final ? json(*u.util_final) : json(nullptr)}});
    json detaches = json::object();
    for (std::size_t i = 0; i < stats.robots().size(); ++i)
        if (stats.robots()[i].detaches > 0) detaches[w.robots[i].name] = stats.robots()[i].detaches;

    json out = {
        {"troupe_version", TROUPE_VERSION},
        {"world", w.name},
        {"world_file", info.world_file},
        {"world_hash", info.world_hash},
        {"seed", trial.seed()},
        {"mode", info.mode},
        {"status", status_of(trial.end_reason())},
        {"complete", trial.finished() && status_of(trial.end_reason()) != "interrupted"},
        {"end_reason", name_of(trial.end_reason())},
        {"steps", sim.step_index()},
        {"time_step_s", w.time_step_s},
        {"time_limit_s", w.time_limit_s},
        {"sim_time_s", sim.sim_time_s()},
        {"wall_time_s", info.wall_time_s},
        {"stepping_wall_time_s", info.stepping_wall_time_s},
        {"team_size", w.robots.size()},
        // Enough geometry to draw the final state without the world file.
        {"arena", {{"width_m", w.arena.width_m}, {"height_m", w.arena.height_m}}},
        {"home", {{"x_min_m", w.home.x_min_m}, {"x_max_m", w.home.x_max_m}, {"y_min_m", w.home.y_min_m}, {"y_max_m", w.home.y_max_m}}},
        {"walls", walls},
        {"robot_radius_m", w.robot_model.radius_m},
        {"puck_radius_m", w.puck_model.radius_m},
        {"util", m.util()},
        {"util_final", m.util_final()},
        {"util_at", util_at},
        {"longest_without_deposit",
         {{"s", static_cast<double>(stats.longest_without_deposit_steps()) * w.time_step_s},
          {"from_s", static_cast<double>(stats.longest_without_deposit_from_step()) * w.time_step_s},
          {"flagged", stats.stalled(w.time_step_s)},
          {"flag_s", stats.options().stall_flag_s}}},
        {"colours", colours_of(sim)},
        {"deposits", deposits},
        {"robots", robots_of(trial)},
        {"pucks", pucks_of(trial)},
        {"events", events_of(trial)},
        {"counters", info.counters},
        {"robot_detaches", detaches},
        {"state_hash", hex16(sim.state_hash())},
    };
    if (sim.object_count() > 0) out["objects"] = objects_of(sim);  // only a world with objects has the key
    if (!info.round_times_us.empty()) {
        json phases = json::object();
        for (const auto& [phase, h] : info.round_times_us)
            phases[phase] = {{"rounds", h.count()}, {"mean", h.mean_us()}, {"p50", h.percentile_us(0.5)},
                             {"p90", h.percentile_us(0.9)}, {"p99", h.percentile_us(0.99)}, {"max", h.percentile_us(1.0)}};
        out["round_times_us"] = phases;
    }
    return out;
}

std::string results_json(const Trial& trial, const TrialInfo& info) {
    return results_document(trial, info).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string world_file_hash(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return "";
    std::ostringstream text;
    text << in.rdbuf();
    return hex16(fnv1a64(text.str()));
}

}  // namespace troupe
