#include "params.hpp"

#include "param_keys.hpp"

#include "strict_yaml.hpp"


namespace troupe::client {

namespace {

using Reader = StrictYamlReader<ParamsFileError>;

ControllerParams read(const YAML::Node& root, const Reader& r) {
    ControllerParams p;
    if (root.IsNull()) return p;  // an empty file: all defaults
    r.only_keys(root, "", {"random_walk", "collision_avoidance", "visual_servo", "homing", "drop_puck", "timer",
                           "probabilistic", "home"});
    // The numeric keys, section by section, through the one table (param_keys.cpp).
    const auto keys = param_keys();
    for (const char* section : {"random_walk", "collision_avoidance", "visual_servo", "homing", "drop_puck"}) {
        const YAML::Node n = root[section];
        if (!n.IsDefined()) continue;
        const bool avoidance = std::string_view(section) == "collision_avoidance";
        r.only_keys(n, section, keys_of(keys, section, avoidance ? std::vector<std::string>{"obstacle_in"} : std::vector<std::string>{}));
        read_number_keys(r, n, section, keys, p);
    }
    for (const auto& [outer, inner] : {std::pair{"timer", std::vector<std::string>{"alarm_steps"}},
                                       std::pair{"probabilistic", std::vector<std::string>{"p_ignore", "p_drop"}}}) {
        const YAML::Node n = root[outer];
        if (!n.IsDefined()) continue;
        r.only_keys(n, outer, inner);
        for (const std::string& key : inner) {
            const std::string section = std::string(outer) + "." + key;
            if (!n[key].IsDefined()) continue;
            r.only_keys(n[key], section, keys_of(keys, section));
            read_number_keys(r, n[key], section, keys, p);
        }
    }
    if (const YAML::Node n = root["collision_avoidance"]; n.IsDefined()) {
        const std::string path = "collision_avoidance";
        auto& c = p.collision_avoidance;
        const std::string zone = r.get<std::string>(n, path, "obstacle_in", "path");
        if (zone == "path") c.obstacle_in = ObstacleZone::Path;
        else if (zone == "field_of_view") c.obstacle_in = ObstacleZone::FieldOfView;
        else r.fail(n["obstacle_in"], path + ".obstacle_in", "must be path or field_of_view (got '" + zone + "')");
        if (c.turn_rate_max_dps < c.turn_rate_min_dps) r.fail(n, path, "turn_rate_max_dps must be >= turn_rate_min_dps");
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
    return guard_yaml<ParamsFileError>(name, [&] { return read(parse_strict_yaml<ParamsFileError>(yaml_text, name), Reader(name)); });
}

ControllerParams load_params_file(const std::string& path) {
    return load_params_text(read_config_file<ParamsFileError>(path, "parameter file"), path);
}

}  // namespace troupe::client
