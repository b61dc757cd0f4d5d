#include "params.hpp"

#include "strict_yaml.hpp"


namespace troupe::client {

namespace {

using Reader = StrictYamlReader<ParamsFileError>;

double rate(const Reader& r, const YAML::Node& n, const std::string& path, const char* key, double fallback) {
    return r.non_negative(n, path, key, fallback);
}

void per_colour_probability(const Reader& r, const YAML::Node& n, const std::string& path, std::array<double, 3>& out) {
    if (!n.IsDefined()) return;
    r.only_keys(n, path, {"red", "green", "blue"});
    const char* keys[] = {"red", "green", "blue"};
    for (int c = 0; c < 3; ++c) {
        out[c] = r.get<double>(n, path, keys[c], out[c]);
        if (out[c] < 0.0 || out[c] > 1.0)
            r.fail(n[keys[c]], path + "." + keys[c], "must be a probability in [0, 1] (got " + Reader::num(out[c]) + ")");
    }
}

ControllerParams read(const YAML::Node& root, const Reader& r) {
    ControllerParams p;
    if (root.IsNull()) return p;  // an empty file: all defaults
    r.only_keys(root, "", {"random_walk", "collision_avoidance", "visual_servo", "homing", "drop_puck", "timer",
                           "probabilistic", "home"});
    if (const YAML::Node n = root["random_walk"]; n.IsDefined()) {
        r.only_keys(n, "random_walk", {"forward_mps", "turn_rate_max_dps", "redraw_steps"});
        p.random_walk.forward_mps = rate(r, n, "random_walk", "forward_mps", p.random_walk.forward_mps);
        p.random_walk.turn_rate_max_dps = rate(r, n, "random_walk", "turn_rate_max_dps", p.random_walk.turn_rate_max_dps);
        p.random_walk.redraw_steps = r.positive_int(n, "random_walk", "redraw_steps", p.random_walk.redraw_steps);
    }
    if (const YAML::Node n = root["collision_avoidance"]; n.IsDefined()) {
        const std::string path = "collision_avoidance";
        r.only_keys(n, path, {"obstacle_range_m", "obstacle_in", "path_half_width_m", "turn_rate_min_dps",
                              "turn_rate_max_dps", "steps"});
        auto& c = p.collision_avoidance;
        c.obstacle_range_m = r.positive(n, path, "obstacle_range_m", c.obstacle_range_m);
        const std::string zone = r.get<std::string>(n, path, "obstacle_in", c.obstacle_in == ObstacleZone::Path ? "path" : "field_of_view");
        if (zone == "path") c.obstacle_in = ObstacleZone::Path;
        else if (zone == "field_of_view") c.obstacle_in = ObstacleZone::FieldOfView;
        else r.fail(n["obstacle_in"], path + ".obstacle_in", "must be path or field_of_view (got '" + zone + "')");
        c.path_half_width_m = r.positive(n, path, "path_half_width_m", c.path_half_width_m);
        c.turn_rate_min_dps = rate(r, n, path, "turn_rate_min_dps", c.turn_rate_min_dps);
        c.turn_rate_max_dps = rate(r, n, path, "turn_rate_max_dps", c.turn_rate_max_dps);
        if (c.turn_rate_max_dps < c.turn_rate_min_dps) r.fail(n, path, "turn_rate_max_dps must be >= turn_rate_min_dps");
        c.steps = r.positive_int(n, path, "steps", c.steps);
    }
    if (const YAML::Node n = root["visual_servo"]; n.IsDefined()) {
        const std::string path = "visual_servo";
        r.only_keys(n, path, {"detect_range_m", "forward_mps", "gain_per_s", "max_turn_rate_dps"});
        auto& v = p.visual_servo;
        v.detect_range_m = r.positive(n, path, "detect_range_m", v.detect_range_m);
        v.forward_mps = rate(r, n, path, "forward_mps", v.forward_mps);
        v.gain_per_s = r.positive(n, path, "gain_per_s", v.gain_per_s);
        v.max_turn_rate_dps = r.positive(n, path, "max_turn_rate_dps", v.max_turn_rate_dps);
    }
    if (const YAML::Node n = root["homing"]; n.IsDefined()) {
        const std::string path = "homing";
        r.only_keys(n, path, {"forward_mps", "gain_per_s", "max_turn_rate_dps", "turn_in_place_deg"});
        auto& h = p.homing;
        h.forward_mps = rate(r, n, path, "forward_mps", h.forward_mps);
        h.gain_per_s = r.positive(n, path, "gain_per_s", h.gain_per_s);
        h.max_turn_rate_dps = r.positive(n, path, "max_turn_rate_dps", h.max_turn_rate_dps);
        h.turn_in_place_deg = r.positive(n, path, "turn_in_place_deg", h.turn_in_place_deg);
    }
    if (const YAML::Node n = root["drop_puck"]; n.IsDefined()) {
        const std::string path = "drop_puck";
        r.only_keys(n, path, {"back_off_steps", "back_off_mps", "turn_away_steps", "turn_away_dps"});
        auto& d = p.drop_puck;
        d.back_off_steps = static_cast<int>(r.non_negative(n, path, "back_off_steps", d.back_off_steps));
        d.back_off_mps = rate(r, n, path, "back_off_mps", d.back_off_mps);
        d.turn_away_steps = static_cast<int>(r.non_negative(n, path, "turn_away_steps", d.turn_away_steps));
        d.turn_away_dps = rate(r, n, path, "turn_away_dps", d.turn_away_dps);
    }
    if (const YAML::Node n = root["timer"]; n.IsDefined()) {
        r.only_keys(n, "timer", {"alarm_steps"});
        if (const YAML::Node a = n["alarm_steps"]; a.IsDefined()) {
            r.only_keys(a, "timer.alarm_steps", {"red", "green", "blue"});
            const char* keys[] = {"red", "green", "blue"};
            for (int c = 0; c < 3; ++c) {
                p.timer.alarm_steps[c] = r.get<long>(a, "timer.alarm_steps", keys[c], p.timer.alarm_steps[c]);
                if (p.timer.alarm_steps[c] < 0)
                    r.fail(a[keys[c]], std::string("timer.alarm_steps.") + keys[c], "must be >= 0");
            }
        }
    }
    if (const YAML::Node n = root["probabilistic"]; n.IsDefined()) {
        r.only_keys(n, "probabilistic", {"p_ignore", "p_drop"});
        per_colour_probability(r, n["p_ignore"], "probabilistic.p_ignore", p.probabilistic.p_ignore);
        per_colour_probability(r, n["p_drop"], "probabilistic.p_drop", p.probabilistic.p_drop);
    }
    if (const YAML::Node n = root["home"]; n.IsDefined()) {
        r.only_keys(n, "home", {"x_min_m", "x_max_m", "y_min_m", "y_max_m"});
        for (const char* k : {"x_min_m", "x_max_m", "y_min_m", "y_max_m"})
            if (!n[k].IsDefined()) r.fail(n, std::string("home.") + k, "missing");
        p.home = {r.get<double>(n, "home", "x_min_m", 0), r.get<double>(n, "home", "x_max_m", 0),
                  r.get<double>(n, "home", "y_min_m", 0), r.get<double>(n, "home", "y_max_m", 0)};
        if (!(p.home.x_max_m > p.home.x_min_m && p.home.y_max_m > p.home.y_min_m)) r.fail(n, "home", "is empty");
        p.home_override = true;
    }
    return p;
}

}  // namespace

ControllerParams load_params_text(const std::string& yaml_text, const std::string& name) {
    return read(parse_strict_yaml<ParamsFileError>(yaml_text, name), Reader(name));
}

ControllerParams load_params_file(const std::string& path) {
    return load_params_text(read_config_file<ParamsFileError>(path, "parameter file"), path);
}

}  // namespace troupe::client
