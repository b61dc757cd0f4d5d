#include "experiment.hpp"

#include "algorithms.hpp"
#include "event_loader.hpp"
#include "hash.hpp"
#include "param_keys.hpp"
#include "plain_name.hpp"
#include "world_keys.hpp"
#include "world_loader.hpp"
#include "rng.hpp"
#include "strict_yaml.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <set>
#include <sstream>

namespace troupe::run {

namespace {

namespace fs = std::filesystem;
using Reader = StrictYamlReader<ExperimentFileError>;

std::vector<std::string> string_list(const Reader& r, const YAML::Node& root, const char* key, bool required) {
    const YAML::Node n = root[key];
    if (!n.IsDefined()) {
        if (required) r.fail(root, key, "missing");
        return {};
    }
    if (!n.IsSequence() || n.size() == 0) r.fail(n, key, "must be a non-empty list");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(r.as<std::string>(n[i], std::string(key) + "[" + std::to_string(i) + "]"));
    return out;
}

bool is_algorithm(const std::string& name) {
    const auto names = client::algorithm_names();
    return std::find(names.begin(), names.end(), name) != names.end();
}

std::string algorithm_list() {
    std::string out;
    for (const std::string& n : client::algorithm_names()) out += (out.empty() ? "" : ", ") + n;
    return out;
}

std::uint64_t hash_file(const std::string& path) {
    return path.empty() ? 0 : fnv1a64(read_config_file<ExperimentFileError>(path, "file"));
}

// The world a trial of the experiment sees: the file's, with the team and time
// limit the experiment sets (robots named robot0..N-1 on the start line).
WorldDef world_as_run(const std::string& path, int robots, double time_limit_s) {
    WorldDef w = load_world_file(path);
    if (robots > 0) {
        const std::vector<RobotDef> old = w.robots;
        w.robots.clear();
        for (int i = 0; i < robots; ++i)  // robot i of the model of the world's robot i mod N, as the runner lays them out
            w.robots.push_back({"robot" + std::to_string(i), {}, old.empty() ? 0 : old[static_cast<std::size_t>(i) % old.size()].model});
    }
    if (time_limit_s > 0) w.time_limit_s = time_limit_s;
    return w;
}

// A name that goes into folder names (the experiment's, a condition's, a reading's): a
// trial's folder joins several of them, and a folder's name has at most 255 bytes.
void check_name_length(const Reader& r, const YAML::Node& at, const std::string& path, const std::string& name) {
    if (name.size() > kMaxExperimentNameChars)
        r.fail(at, path, "is " + std::to_string(name.size()) + " characters; at most " + std::to_string(kMaxExperimentNameChars) +
                             " are taken (it goes into folder names)");
}

// The trials the matrix holds: trials × worlds × algorithms × parameter files × team sizes ×
// conditions × readings × layouts, multiplied in 64 bits and refused past kMaxExperimentTrials
// before anything is expanded (each factor is at most a list's length, the product so far at
// most the limit, so no step overflows).
void check_trial_count(const Reader& r, const YAML::Node& root, const ExperimentDef& e) {
    std::int64_t total = e.trials;
    std::string product = std::to_string(e.trials) + " trials";
    auto times = [&](std::size_t n, const char* what) {
        if (n <= 1) return;
        total *= static_cast<std::int64_t>(n);
        product += " x " + std::to_string(n) + " " + what;
        if (total > kMaxExperimentTrials)
            r.fail(root, "(top level)", product + " make more than " + std::to_string(kMaxExperimentTrials) +
                                            " trials; split the experiment into several files");
    };
    auto length = [&](const char* key) {
        const YAML::Node n = root[key];
        return n.IsDefined() && n.IsSequence() ? n.size() : std::size_t{1};
    };
    times(e.worlds.size(), "worlds");
    times(e.algorithms.size(), "algorithms");
    times(e.params.size(), "parameter files");
    times(e.robots.size(), "team sizes");
    times(length("conditions"), "conditions");
    times(length("readings"), "readings");
    times(length("layouts"), "layouts");
}

// The name of an axis's entry (a condition, a reading): it becomes part of
// folder names and cells, so it is required, plain and unique in its list.
std::string entry_name(const Reader& r, const YAML::Node& entry, const std::string& path, std::set<std::string>& names) {
    const std::string name = r.get<std::string>(entry, path, "name", "");
    if (name.empty()) r.fail(entry, path + ".name", "missing");
    if (!is_plain_name(name)) r.fail(entry["name"], path + ".name", "may hold only letters, digits, '_' and '-'");
    check_name_length(r, entry["name"], path + ".name", name);
    if (!names.insert(name).second) r.fail(entry["name"], path + ".name", "'" + name + "' is used twice");
    return name;
}

// events: (for every trial) and conditions: [{name, events}], each list
// checked against every world and team size of the experiment, so an error
// names this file's line.
void read_conditions(const Reader& r, const YAML::Node& root, ExperimentDef& e) {
    auto checked = [&](const YAML::Node& list) {
        if (!list.IsDefined()) return std::string();
        r.not_null(list, "events");
        for (const std::string& world : e.worlds)
            for (int robots : e.robots) {
                WorldDef w;
                try {
                    w = world_as_run(world, robots, e.time_limit_s);
                } catch (const WorldFileError& err) {
                    throw ExperimentFileError(std::string(err.what()));
                }
                read_events(r, list, w, "experiment");
            }
        YAML::Node copy = YAML::Clone(list);
        for (std::size_t i = 0; i < copy.size(); ++i) copy[i]["source"] = "experiment";
        YAML::Emitter out;
        out << copy;
        return std::string(out.c_str());
    };
    const std::string common = checked(root["events"]);
    e.conditions.clear();
    const YAML::Node list = root["conditions"];
    if (!list.IsDefined()) {
        e.conditions.push_back({"", common});
        return;
    }
    if (!list.IsSequence() || list.size() == 0) r.fail(list, "conditions", "must be a non-empty list of {name, events}");
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = "conditions[" + std::to_string(i) + "]";
        r.only_keys(list[i], path, {"name", "events"});
        ConditionDef c;
        c.name = entry_name(r, list[i], path, names);
        if (list[i]["events"].IsDefined() && !root["events"].IsDefined()) {
            c.events_yaml = checked(list[i]["events"]);
        } else if (list[i]["events"].IsDefined()) {
            // The experiment's events, then the condition's, as one list in time order.
            YAML::Node both(YAML::NodeType::Sequence);
            for (const auto& ev : root["events"]) both.push_back(ev);
            for (const auto& ev : list[i]["events"]) both.push_back(ev);
            c.events_yaml = checked(both);
        } else {
            c.events_yaml = common;
        }
        e.conditions.push_back(c);
    }
}

// readings: [{name, set: {key: value, ...}}]; each key a world or parameter key, in its range.
void read_readings(const Reader& r, const YAML::Node& root, ExperimentDef& e) {
    const YAML::Node list = root["readings"];
    if (!list.IsDefined()) return;
    if (!list.IsSequence() || list.size() == 0) r.fail(list, "readings", "must be a non-empty list of {name, set}");
    e.readings.clear();
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = "readings[" + std::to_string(i) + "]";
        r.only_keys(list[i], path, {"name", "set"});
        ReadingDef reading;
        reading.name = entry_name(r, list[i], path, names);
        const YAML::Node set = list[i]["set"];
        r.not_null(set, path + ".set");
        if (set.IsDefined()) {
            if (!set.IsMap()) r.fail(set, path + ".set", "must be a mapping of world or parameter keys to values");
            for (const auto& kv : set) {
                const std::string key = kv.first.as<std::string>();
                const std::string where = path + ".set." + key;
                const double value = r.as<double>(kv.second, where);
                if (const std::string why = check_setting(key, value); !why.empty()) r.fail(kv.second, where, why);
                if (key == "time_limit_s" && e.time_limit_s > 0)
                    r.fail(kv.second, where, "the experiment sets time_limit_s already; set it in one place");
                reading.settings.push_back({key, value});
            }
        }
        e.readings.push_back(reading);
    }
}

// layouts: [own, 3, 17, ...]: the world's own layout, or its grid shuffled by that pucks.shuffle_seed.
void read_layouts(const Reader& r, const YAML::Node& root, ExperimentDef& e) {
    const YAML::Node list = root["layouts"];
    if (!list.IsDefined()) return;
    if (!list.IsSequence() || list.size() == 0) r.fail(list, "layouts", "must be a non-empty list of 'own' and shuffle seeds");
    e.layouts.clear();
    std::set<std::int64_t> seen;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = "layouts[" + std::to_string(i) + "]";
        const std::string text = r.as<std::string>(list[i], path);
        std::int64_t layout = kOwnLayout;
        if (text != "own") {
            layout = r.as<std::int64_t>(list[i], path);
            if (layout < 0 || layout > (std::int64_t{1} << 53))
                r.fail(list[i], path, "must be 'own' or a shuffle seed from 0 to 2^53 (got " + text + ")");
        }
        if (!seen.insert(layout).second) r.fail(list[i], path, "'" + text + "' is used twice");
        e.layouts.push_back(layout);
    }
    for (const std::string& world : e.worlds)
        if (e.layouts != std::vector<std::int64_t>{kOwnLayout} && !load_config_file<ExperimentFileError>(world, "world file")["pucks"]["grid"].IsDefined())
            r.fail(list, "layouts", "needs worlds whose pucks are a grid (pucks.grid); " + world + " lists its pucks");
}

}  // namespace

bool is_world_setting(const std::string& key) { return find_world_key(key) != nullptr; }

std::string check_setting(const std::string& key, double value) {
    if (const WorldKey* k = find_world_key(key)) return value_error(*k, value);
    if (const client::ParamKey* k = client::find_param_key(key)) return value_error(*k, value);
    return "'" + key + "' is neither a world key (troupe-server --world-keys) nor a parameter key (troupe-robot --param-keys)";
}

Setting parse_setting(const std::string& text) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--set takes KEY=VALUE, e.g. random_walk.forward_mps=0.2 (got '" + text + "')");
    Setting s{text.substr(0, eq), 0.0};
    const std::string value = text.substr(eq + 1);
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), s.value);
    if (ec != std::errc() || end != value.data() + value.size())
        throw std::invalid_argument("--set " + s.key + ": '" + value + "' is not a number");
    if (const std::string why = check_setting(s.key, s.value); !why.empty()) throw std::invalid_argument("--set " + s.key + ": " + why);
    return s;
}

std::string layout_name(std::int64_t layout) { return layout == kOwnLayout ? "" : "shuffle" + std::to_string(layout); }

// The loader proper; load_experiment_text guards it.
static ExperimentDef read_experiment(const std::string& yaml_text, const std::string& name, const std::string& base_dir);

ExperimentDef load_experiment_text(const std::string& yaml_text, const std::string& name, const std::string& base_dir) {
    return guard_yaml<ExperimentFileError>(name, [&] { return read_experiment(yaml_text, name, base_dir); });
}

static ExperimentDef read_experiment(const std::string& yaml_text, const std::string& name, const std::string& base_dir) {
    const Reader r(name);
    const YAML::Node root = parse_strict_yaml<ExperimentFileError>(yaml_text, name);
    if (!root.IsMap()) r.fail(root, "(top level)", "an experiment file is a mapping (see docs/EXPERIMENTS.md)");
    r.only_keys(root, "", {"name", "worlds", "algorithms", "params", "trials", "base_seed", "robots", "time_limit_s",
                           "events", "conditions", "readings", "layouts"});
    ExperimentDef e;
    e.name = r.get<std::string>(root, "", "name", "");
    if (e.name.empty()) r.fail(root, "name", "missing (it names the results folder)");
    if (!is_plain_name(e.name)) r.fail(root["name"], "name", "may hold only letters, digits, '_' and '-'");
    check_name_length(r, root["name"], "name", e.name);
    auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? p : (fs::path(base_dir) / p).lexically_normal().string(); };
    // Why path cannot be read as a file of this kind ("" when it can). Without throwing: a path the
    // system refuses (too long, say) is as missing as an absent file; a FIFO or a device is named so.
    auto file_error = [](const std::string& kind, const std::string& path) -> std::string {
        std::error_code ec;
        const fs::file_status st = fs::status(path, ec);
        if (ec || !fs::exists(st)) return "no such " + kind + ": " + path;
        if (!fs::is_regular_file(st)) return "the " + kind + " " + path + " is not a regular file";
        return "";
    };
    for (const std::string& w : string_list(r, root, "worlds", true)) {
        if (const std::string why = file_error("world file", resolve(w)); !why.empty()) r.fail(root["worlds"], "worlds", why);
        e.worlds.push_back(resolve(w));
    }
    e.algorithms = string_list(r, root, "algorithms", true);
    for (std::size_t i = 0; i < e.algorithms.size(); ++i)
        if (!is_algorithm(e.algorithms[i]))
            r.fail(root["algorithms"][i], "algorithms[" + std::to_string(i) + "]",
                   "unknown algorithm '" + e.algorithms[i] + "' (expected " + algorithm_list() + ")");
    for (const std::string& p : string_list(r, root, "params", false)) {
        if (p == "default") { e.params.push_back(""); continue; }
        if (const std::string why = file_error("parameter file", resolve(p)); !why.empty()) r.fail(root["params"], "params", why);
        e.params.push_back(resolve(p));
    }
    if (e.params.empty()) e.params.push_back("");
    e.trials = r.positive_int(root, "", "trials", e.trials);
    if (e.trials > 1000000) r.fail(root["trials"], "trials", "must be from 1 to 1000000 (got " + std::to_string(e.trials) + ")");
    e.base_seed = r.get<std::uint64_t>(root, "", "base_seed", e.base_seed);
    if (const YAML::Node n = root["robots"]; n.IsDefined()) {
        // One team size, or a list of them (another axis of the matrix).
        e.robots.clear();
        if (n.IsSequence()) {
            if (n.size() == 0) r.fail(n, "robots", "must be a team size or a non-empty list of them");
            for (std::size_t i = 0; i < n.size(); ++i) e.robots.push_back(r.as<int>(n[i], "robots[" + std::to_string(i) + "]"));
        } else {
            e.robots.push_back(r.as<int>(n, "robots"));
        }
        for (int count : e.robots)
            if (count < 0 || count > 100000) r.fail(n, "robots", "must be from 0 to 100000 (0: the world's own robots)");
    }
    e.time_limit_s = r.non_negative(root, "", "time_limit_s", 0.0);
    if (e.time_limit_s > 1e7) r.fail(root["time_limit_s"], "time_limit_s", "must be from 0 to 1e+07 s (0: the world's own)");
    check_trial_count(r, root, e);
    read_conditions(r, root, e);
    read_readings(r, root, e);
    read_layouts(r, root, e);
    return e;
}

ExperimentDef load_experiment_file(const std::string& path) {
    return load_experiment_text(read_config_file<ExperimentFileError>(path, "experiment file"), path,
                                fs::path(path).parent_path().string());
}

namespace {

// The trials of one cell: the cell's fields are set in proto; each trial gets its number, seed and key.
void add_trials(std::vector<TrialSpec>& out, const ExperimentDef& e, const TrialSpec& proto, std::uint64_t world_hash,
                std::uint64_t params_hash, const std::string& version) {
    for (int t = 0; t < e.trials; ++t) {
        TrialSpec s = proto;
        s.index = out.size();
        s.trial = t;
        // The seed names the cell by its content, not its position in the file; not the
        // condition, reading or layout, so that these are compared on the same random draws.
        const std::string cell = s.world_name + "|" + s.algorithm + "|" + fs::path(s.params).filename().string() +
                                 (s.robots > 0 ? "|r" + std::to_string(s.robots) : "") + "|" + std::to_string(t);
        s.seed = Stream(e.base_seed, "trial-seed/" + cell).next_u64() >> 1;
        std::ostringstream what;
        what << hex16(world_hash) << '|' << s.algorithm << '|' << hex16(params_hash) << '|' << s.seed << '|' << s.robots << '|'
             << s.time_limit_s << '|' << version;
        if (!s.condition.empty() || !s.events_yaml.empty()) what << '|' << s.condition << '|' << s.events_yaml;
        if (!s.reading.empty() || !s.settings.empty()) {
            what << '|' << s.reading;
            for (const Setting& set : s.settings) what << '|' << set.key << '=' << number_text_exact(set.value);
        }
        if (s.layout != kOwnLayout) what << "|layout=" << s.layout;
        s.key = s.world_name + "-" + s.algorithm + (s.robots > 0 ? "-r" + std::to_string(s.robots) : "") +
                (s.condition.empty() ? "" : "-" + s.condition) + (s.reading.empty() ? "" : "-" + s.reading) +
                (s.layout == kOwnLayout ? "" : "-" + layout_name(s.layout)) + "-t" + std::to_string(t) + "-" +
                hex16(fnv1a64(what.str()));
        out.push_back(s);
    }
}

}  // namespace

std::vector<TrialSpec> expand(const ExperimentDef& e, const std::string& version) {
    std::vector<TrialSpec> out;
    for (const std::string& world : e.worlds) {
        TrialSpec cell;
        cell.world = world;
        cell.world_name = fs::path(world).stem().string();
        cell.time_limit_s = e.time_limit_s;
        const std::uint64_t world_hash = hash_file(world);
        const int world_robots = world_robot_count(world);
        for (const std::string& algorithm : e.algorithms) {
            cell.algorithm = algorithm;
            for (const std::string& params : e.params) {
                cell.params = params;
                const std::uint64_t params_hash = hash_file(params);
                for (const int robots : e.robots) {
                    cell.robots = robots;
                    cell.team_size = robots > 0 ? robots : world_robots;
                    for (const ConditionDef& condition : e.conditions) {
                        cell.condition = condition.name;
                        cell.events_yaml = condition.events_yaml;
                        for (const ReadingDef& reading : e.readings) {
                            cell.reading = reading.name;
                            cell.settings = reading.settings;
                            for (const std::int64_t layout : e.layouts) {
                                cell.layout = layout;
                                add_trials(out, e, cell, world_hash, params_hash, version);
                            }
                        }
                    }
                }
            }
        }
    }
    return out;
}

int world_robot_count(const std::string& world_path) {
    try {
        const YAML::Node robots = load_config_file<ExperimentFileError>(world_path, "world file")["robots"];
        return robots.IsSequence() ? static_cast<int>(robots.size()) : 0;
    } catch (const std::exception&) {
        return 0;  // the server reports a bad world file with its line and key
    }
}

std::string cell_name(const std::string& world, const std::string& algorithm, const std::string& params, int team_size,
                      const std::string& condition, const std::string& reading, const std::string& layout) {
    return world + "/" + algorithm + "/" + params + "/" + std::to_string(team_size) + (condition.empty() ? "" : "/" + condition) +
           (reading.empty() ? "" : "/reading=" + reading) + (layout.empty() ? "" : "/" + layout);
}

std::string TrialSpec::cell() const {
    return cell_name(world_name, algorithm, params.empty() ? "default" : fs::path(params).filename().string(), team_size,
                     condition, reading, layout_name(layout));
}

std::vector<TrialSpec> shard(const std::vector<TrialSpec>& trials, int k, int n) {
    std::vector<TrialSpec> out;
    for (const TrialSpec& t : trials)
        if (static_cast<int>(t.index % static_cast<std::size_t>(n)) == k - 1) out.push_back(t);
    return out;
}

std::pair<int, int> parse_shard(const std::string& text) {
    const auto slash = text.find('/');
    int k = 0, n = 0;
    try {
        if (slash == std::string::npos) throw std::invalid_argument("");
        std::size_t used = 0;
        k = std::stoi(text.substr(0, slash), &used);
        if (used != slash) throw std::invalid_argument("");
        n = std::stoi(text.substr(slash + 1), &used);
        if (used != text.size() - slash - 1) throw std::invalid_argument("");
    } catch (const std::exception&) {
        throw std::invalid_argument("--shard takes K/N, e.g. 2/8 (got '" + text + "')");
    }
    if (n < 1 || k < 1 || k > n) throw std::invalid_argument("--shard K/N needs 1 <= K <= N (got '" + text + "')");
    return {k, n};
}

}  // namespace troupe::run
