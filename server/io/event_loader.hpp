// The `events:` list of a world file or an experiment file (docs/WORLDS.md,
// "Events"), read strictly into WorldEvents: an unknown event, key, robot or
// colour, a puck that is not there, or a time past the world's limit is an
// error naming the file, line and key. The same reader serves both files, so
// an experiment's events are checked against each of its worlds.
//
//   - {at_s: 300, event: robot_fail, robot: robot0, mode: stop}     # or mode: kill
//   - {at_s: 900, event: robot_recover, robot: robot0}
//   - {at_s: 600, event: robot_join, robot: robot4, to: start_line}  # or to: random, or to: {x_m, y_m, heading_deg}
//   - {at_step: 4000, event: puck_move, pucks: all, to: random}       # pucks: all, red|green|blue, or an index
//   - {at_s: 100, event: puck_add, colour: red, to: {x_m: 3, y_m: 4}}
//   - {at_s: 100, event: puck_remove, pucks: 5}
#pragma once

#include "channel_prefix.hpp"
#include "plain_name.hpp"
#include "strict_yaml.hpp"
#include "world_def.hpp"

#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace troupe {

inline constexpr std::size_t kMaxEventSourceBytes = 64;  // an event's `source:` (it goes into the results)

// A robot's name, in a world's robots or a robot_join event: plain, and short enough that
// its channels fit LCM's limit under a one-character prefix (a server checks it again under
// its own prefix: channel_prefix.hpp).
template <class Error>
void check_robot_name(const StrictYamlReader<Error>& r, const YAML::Node& at, const std::string& path, const std::string& name) {
    if (!is_plain_name(name)) r.fail(at, path, "may hold only letters, digits, '_' and '-' (it is part of LCM channel names)");
    if (name.size() > kMaxRobotNameChars)
        r.fail(at, path, "is " + std::to_string(name.size()) + " characters; a robot's name has at most " +
                             std::to_string(kMaxRobotNameChars) + ", fewer under a longer channel prefix (PREFIX/NAME" +
                             std::string(kLongestRobotChannelSuffix) + " must fit LCM's " + std::to_string(kMaxLcmChannelChars) + ")");
}

template <class Error>
std::vector<WorldEvent> read_events(const StrictYamlReader<Error>& r, const YAML::Node& list, const WorldDef& w,
                                    const std::string& default_source) {
    using Reader = StrictYamlReader<Error>;
    std::vector<WorldEvent> out;
    if (!list.IsDefined()) return out;
    r.not_null(list, "events");
    if (!list.IsSequence()) r.fail(list, "events", "must be a list of events (docs/WORLDS.md, \"Events\")");
    std::set<std::string> robots;  // the robots there are, as the events go by
    for (const RobotDef& robot : w.robots) robots.insert(robot.name);
    int pucks = static_cast<int>(w.pucks.size());
    const std::int64_t limit = w.time_limit_steps();
    for (std::size_t i = 0; i < list.size(); ++i) {
        const YAML::Node n = list[i];
        const std::string path = "events[" + std::to_string(i) + "]";
        r.only_keys(n, path, {"at_s", "at_step", "event", "robot", "mode", "pucks", "colour", "to", "source", "model"});
        WorldEvent e;
        e.source = r.template get<std::string>(n, path, "source", default_source);
        if (e.source.size() > kMaxEventSourceBytes)
            r.fail(n["source"], path + ".source", "is " + std::to_string(e.source.size()) + " bytes; at most " +
                                                     std::to_string(kMaxEventSourceBytes) + " are taken");
        if (n["at_s"].IsDefined() == n["at_step"].IsDefined()) r.fail(n, path, "give its time as at_s or as at_step (one of them)");
        if (n["at_s"].IsDefined()) {
            const double t = r.non_negative(n, path, "at_s", 0.0);
            // Compared as a double first: a time past the limit (1e300 s) does not fit a step number.
            const double step = std::round(t / w.time_step_s);
            e.step = step < static_cast<double>(limit) ? static_cast<std::int64_t>(step) : limit;
        } else {
            e.step = r.template get<std::int64_t>(n, path, "at_step", 0);
            if (e.step < 0) r.fail(n["at_step"], path + ".at_step", "must be >= 0");
        }
        const YAML::Node when = n["at_s"].IsDefined() ? n["at_s"] : n["at_step"];
        if (e.step >= limit)
            r.fail(when, path + (n["at_s"].IsDefined() ? ".at_s" : ".at_step"),
                   "lies at or past the world's time limit (" + Reader::num(w.time_limit_s) + " s, step " + std::to_string(limit) + ")");
        if (!out.empty() && e.step < out.back().step)
            r.fail(when, path, "events must be listed in time order (this one comes before the one above it)");
        const std::string kind = r.template get<std::string>(n, path, "event", "");
        const auto k = event_kind_from_name(kind);
        if (!k) r.fail(n["event"].IsDefined() ? n["event"] : n, path + ".event",
                       "unknown event '" + kind + "' (expected robot_fail, robot_recover, robot_join, puck_move, puck_add or puck_remove)");
        e.kind = *k;
        auto allow = [&](std::initializer_list<const char*> keys) {
            for (const auto& kv : n) {
                const std::string key = kv.first.template as<std::string>();
                bool ok = key == "at_s" || key == "at_step" || key == "event" || key == "source";
                for (const char* a : keys) ok = ok || key == a;
                if (!ok) r.fail(kv.first, path + "." + key, "does not go with " + kind);
            }
        };
        auto robot_name = [&]() {
            e.robot = r.template get<std::string>(n, path, "robot", "");
            if (e.robot.empty()) r.fail(n, path + ".robot", "missing");
        };
        auto placement = [&](bool robot, bool pose_allowed) {
            const YAML::Node to = n["to"];
            if (!to.IsDefined()) r.fail(n, path + ".to", robot ? "missing (start_line, random or {x_m, y_m, heading_deg})" : "missing (random or {x_m, y_m})");
            if (to.IsScalar()) {
                const std::string where = to.Scalar();
                if (where == "random") e.placement = Placement::Random;
                else if (where == "start_line" && robot) e.placement = Placement::StartLine;
                else r.fail(to, path + ".to", robot ? "must be start_line, random or a pose" : "must be random or a pose");
                return;
            }
            if (!pose_allowed) r.fail(to, path + ".to", "several pucks cannot all go to one pose: use to: random");
            if (robot) r.only_keys(to, path + ".to", {"x_m", "y_m", "heading_deg"});
            else r.only_keys(to, path + ".to", {"x_m", "y_m"});
            if (!to["x_m"].IsDefined() || !to["y_m"].IsDefined()) r.fail(to, path + ".to", "needs x_m and y_m");
            e.placement = Placement::Pose;
            e.pose.x_m = r.template get<double>(to, path + ".to", "x_m", 0.0);
            e.pose.y_m = r.template get<double>(to, path + ".to", "y_m", 0.0);
            e.pose.yaw_rad = wrap_angle(deg_to_rad(r.template get<double>(to, path + ".to", "heading_deg", 0.0)));
            const double radius = robot ? w.models()[static_cast<std::size_t>(std::max(0, w.model_index(e.model)))].body.radius_m
                                        : w.puck_model.radius_m;
            if (e.pose.x_m < radius || e.pose.x_m > w.arena.width_m - radius || e.pose.y_m < radius ||
                e.pose.y_m > w.arena.height_m - radius)
                r.fail(to, path + ".to", "(" + Reader::num(e.pose.x_m) + ", " + Reader::num(e.pose.y_m) + ") lies outside the " +
                                             Reader::num(w.arena.width_m) + " x " + Reader::num(w.arena.height_m) + " m arena");
        };
        auto colour_of = [&](const YAML::Node& v, const std::string& key) {
            const auto c = colour_from_name(v.Scalar());
            if (!v.IsScalar() || !c) r.fail(v, path + "." + key, "must be red, green or blue (got '" + (v.IsScalar() ? v.Scalar() : "?") + "')");
            return *c;
        };
        auto puck_set = [&]() {
            const YAML::Node v = n["pucks"];
            if (!v.IsDefined()) r.fail(n, path + ".pucks", "missing (all, a colour, or a puck's index)");
            if (!v.IsScalar()) r.fail(v, path + ".pucks", "must be all, red, green, blue or a puck's index");
            if (v.Scalar() == "all") { e.pucks = PuckSet::All; return; }
            if (colour_from_name(v.Scalar())) { e.pucks = PuckSet::Colour; e.colour = colour_of(v, "pucks"); return; }
            e.pucks = PuckSet::One;
            e.puck = r.template as<int>(v, path + ".pucks");
            if (e.puck < 0 || e.puck >= pucks)
                r.fail(v, path + ".pucks", "no puck " + std::to_string(e.puck) + " (the world has " + std::to_string(pucks) + " by then)");
        };
        switch (e.kind) {
            case EventKind::RobotFail: {
                allow({"robot", "mode"});
                robot_name();
                if (!robots.count(e.robot)) r.fail(n["robot"], path + ".robot", "no robot named '" + e.robot + "' in the world by then");
                const std::string mode = r.template get<std::string>(n, path, "mode", "stop");
                if (mode == "stop") e.mode = FailMode::Stop;
                else if (mode == "kill") e.mode = FailMode::Kill;
                else r.fail(n["mode"], path + ".mode", "must be stop or kill (got '" + mode + "')");
                break;
            }
            case EventKind::RobotRecover:
                allow({"robot"});
                robot_name();
                if (!robots.count(e.robot)) r.fail(n["robot"], path + ".robot", "no robot named '" + e.robot + "' in the world by then");
                break;
            case EventKind::RobotJoin:
                allow({"robot", "to", "model"});
                robot_name();
                check_robot_name(r, n["robot"], path + ".robot", e.robot);
                e.model = r.template get<std::string>(n, path, "model", kDefaultModelName);
                if (w.model_index(e.model) < 0)
                    r.fail(n["model"], path + ".model", "no robot model named '" + e.model + "' in the world");
                if (robots.count(e.robot)) r.fail(n["robot"], path + ".robot", "'" + e.robot + "' is in the world already");
                robots.insert(e.robot);
                placement(true, true);
                break;
            case EventKind::PuckMove:
                allow({"pucks", "to"});
                puck_set();
                placement(false, e.pucks == PuckSet::One);
                break;
            case EventKind::PuckAdd:
                allow({"colour", "to"});
                if (!n["colour"].IsDefined()) r.fail(n, path + ".colour", "missing (red, green or blue)");
                e.colour = colour_of(n["colour"], "colour");
                placement(false, true);
                ++pucks;
                break;
            case EventKind::PuckRemove:
                allow({"pucks"});
                puck_set();
                break;
        }
        out.push_back(e);
    }
    return out;
}

}  // namespace troupe
