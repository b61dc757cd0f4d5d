#include "params.hpp"

#include "algorithms.hpp"
#include "param_keys.hpp"

#include "strict_yaml.hpp"

#include <algorithm>

namespace troupe::client {

namespace {

using Reader = StrictYamlReader<ParamsFileError>;

// Reads the mapping n of section (a dotted path) and every deeper section of keys below it.
void read_section(const Reader& r, const YAML::Node& n, const std::string& section, std::span<const ParamKey> keys,
                  ControllerParams& p) {
    std::vector<std::string> deeper;  // the next part of the paths of keys below section, in table order
    for (const ParamKey& k : keys) {
        const std::string_view ks = k.section();
        if (ks.size() <= section.size() || ks.substr(0, section.size()) != section || ks[section.size()] != '.') continue;
        const std::string_view rest = ks.substr(section.size() + 1);
        const std::string next(rest.substr(0, rest.find('.')));
        if (std::find(deeper.begin(), deeper.end(), next) == deeper.end()) deeper.push_back(next);
    }
    std::vector<std::string> allowed = deeper;
    for (const std::string& k : keys_of(keys, section)) allowed.push_back(k);
    r.only_keys(n, section, allowed);
    read_number_keys(r, n, section, keys, p);
    for (const std::string& d : deeper)
        if (n[d].IsDefined()) read_section(r, n[d], section + "." + d, keys, p);
}

ControllerParams read(const YAML::Node& root, const Reader& r) {
    ControllerParams p;
    if (root.IsNull()) return p;  // an empty file: all defaults
    std::vector<std::string> sections = {"random_walk", "collision_avoidance", "visual_servo", "homing", "drop_puck"};
    for (const AlgorithmDef* a : algorithm_table())
        if (!a->keys.empty()) sections.emplace_back(a->name);
    sections.emplace_back("home");
    r.only_keys(root, "", sections);
    // The numeric keys, section by section, through the one table (param_keys.cpp).
    const auto keys = param_keys();
    for (const char* section : {"random_walk", "collision_avoidance", "visual_servo", "homing", "drop_puck"}) {
        const YAML::Node n = root[section];
        if (!n.IsDefined()) continue;
        const bool avoidance = std::string_view(section) == "collision_avoidance";
        r.only_keys(n, section, keys_of(keys, section, avoidance ? std::vector<std::string>{"obstacle_in"} : std::vector<std::string>{}));
        read_number_keys(r, n, section, keys, p);
    }
    // Each algorithm's keys, under its name, as deep as its keys go (timer.alarm_steps.red).
    for (const AlgorithmDef* a : algorithm_table()) {
        const std::string name(a->name);
        if (!a->keys.empty() && root[name].IsDefined()) read_section(r, root[name], name, a->keys, p);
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
