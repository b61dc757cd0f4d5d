#include "score_worker.hpp"

#include "experiment.hpp"
#include "inprocess_trial.hpp"
#include "number_keys.hpp"
#include "algorithms.hpp"
#include "param_keys.hpp"
#include "params.hpp"
#include "results_writer.hpp"
#include "trial_runner.hpp"
#include "world_keys.hpp"
#include "world_loader.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <istream>
#include <ostream>
#include <stdexcept>

namespace troupe::run {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The request as a TrialSpec: the same fields the experiment runner fills.
TrialSpec spec_of(const json& request) {
    static const char* const known[] = {"id", "world", "algorithm", "seed", "params", "set", "robots", "time_limit_s", "layout",
                                        "horizons_s"};
    if (!request.is_object()) throw std::invalid_argument("a request is a JSON object");
    for (const auto& [key, value] : request.items())
        if (std::find(std::begin(known), std::end(known), key) == std::end(known))
            throw std::invalid_argument("unknown field '" + key + "'");
    TrialSpec spec;
    if (!request.contains("world") || !request["world"].is_string()) throw std::invalid_argument("'world' (a world file's path) is missing");
    spec.world = request["world"];
    if (!fs::is_regular_file(spec.world)) throw std::invalid_argument("no such world file: " + spec.world);
    if (!request.contains("algorithm") || !request["algorithm"].is_string()) throw std::invalid_argument("'algorithm' is missing");
    spec.algorithm = request["algorithm"];
    if (!request.contains("seed") || !request["seed"].is_number_integer() ||
        (request["seed"].is_number_integer() && !request["seed"].is_number_unsigned() && request["seed"].get<std::int64_t>() < 0))
        throw std::invalid_argument("'seed' (a whole number >= 0) is missing");
    spec.seed = request["seed"].get<std::uint64_t>();
    if (request.contains("params")) {
        spec.params = request["params"].get<std::string>();
        if (!spec.params.empty() && !fs::is_regular_file(spec.params)) throw std::invalid_argument("no such parameter file: " + spec.params);
    }
    if (request.contains("set")) {
        if (!request["set"].is_object()) throw std::invalid_argument("'set' is an object of world or parameter keys and numbers");
        for (const auto& [key, value] : request["set"].items()) {
            if (!value.is_number()) throw std::invalid_argument("set." + key + ": not a number");
            if (const std::string why = check_setting(key, value.get<double>()); !why.empty())
                throw std::invalid_argument("set." + key + ": " + why);
            spec.settings.push_back({key, value.get<double>()});
        }
    }
    spec.robots = request.value("robots", 0);
    if (spec.robots < 0 || spec.robots > 100000) throw std::invalid_argument("'robots' must be from 0 to 100000");
    spec.time_limit_s = request.value("time_limit_s", 0.0);
    if (!(spec.time_limit_s >= 0 && spec.time_limit_s <= 1e7)) throw std::invalid_argument("'time_limit_s' must be from 0 to 1e+07");
    spec.layout = request.value("layout", kOwnLayout);
    if (spec.layout < kOwnLayout) throw std::invalid_argument("'layout' must be a shuffle seed >= 0 (or -1: the world's own)");
    return spec;
}

}  // namespace

json score_trial(const json& request) {
    const TrialSpec spec = spec_of(request);
    std::vector<std::string> names;
    const WorldDef world = world_of(spec, names);
    const client::ControllerParams params = params_of(spec);
    TrialOptions options;
    if (request.contains("horizons_s")) {
        const json& h = request["horizons_s"];
        if (!h.is_array()) throw std::invalid_argument("'horizons_s' is a list of simulated times, s");
        options.horizons_s.clear();
        for (const json& x : h) {
            if (!x.is_number() || !(x.get<double>() > 0 && x.get<double>() <= 1e7))
                throw std::invalid_argument("'horizons_s' holds times from 0 to 1e+07 s");
            options.horizons_s.push_back(x.get<double>());
        }
    }
    const auto started = std::chrono::steady_clock::now();
    InProcessTrial trial(world, spec.algorithm, spec.seed, params, options);
    trial.run();
    TrialInfo info;
    info.world_file = spec.world;
    info.mode = "inprocess";
    info.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    info.stepping_wall_time_s = info.wall_time_s;
    const json results = results_document(trial.trial(), info);
    json answer = {{"id", request.value("id", json())},
                   {"status", results["status"]},
                   {"util_final", results["util_final"]},
                   {"steps", results["steps"]},
                   {"sim_time_s", results["sim_time_s"]},
                   {"state_hash", results["state_hash"]},
                   {"wall_time_s", info.wall_time_s}};
    json at = json::object();
    for (const auto& u : results["util_at"]) at[number_text_exact(u["horizon_s"].get<double>())] = u["util_final"];
    answer["util_at"] = at;
    int home = 0;
    for (const auto& [colour, c] : results["colours"].items()) home += c["home"].get<int>();
    answer["pucks_home"] = home;
    return answer;
}

json key_tables() {
    json keys = json::array();
    auto add = [&](const auto& k, const char* kind, double value, const json& algorithm) {
        keys.push_back({{"key", std::string(k.path)}, {"kind", kind}, {"unit", std::string(k.unit)}, {"min", k.min}, {"max", k.max},
                        {"integer", k.integer}, {"default", std::isnan(value) ? json(nullptr) : json(value)},
                        {"meaning", std::string(k.meaning)}, {"algorithm", algorithm}});
    };
    const WorldDef world_defaults;
    for (const WorldKey& k : world_number_keys()) add(k, "world", k.get(world_defaults), nullptr);
    const client::ControllerParams param_defaults;
    for (const client::ParamKey& k : client::behaviour_param_keys()) add(k, "params", k.get(param_defaults), nullptr);
    json algorithms = json::array();
    for (const client::AlgorithmDef* a : client::algorithm_table()) {
        json names = json::array(), values = json::array();
        for (const client::ParamKey& k : a->keys) {
            add(k, "params", k.get(param_defaults), std::string(a->name));
            names.push_back(std::string(k.path));
        }
        for (std::string_view v : a->values) values.push_back(std::string(v));
        algorithms.push_back({{"name", std::string(a->name)}, {"title", std::string(a->title)}, {"summary", std::string(a->summary)},
                              {"keys", names}, {"values", values}});
    }
    return {{"keys", keys}, {"algorithms", algorithms}};
}

int serve_scores(std::istream& in, std::ostream& out) {
    int errors = 0;
    for (std::string line; std::getline(in, line);) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        const json request = json::parse(line, nullptr, false);
        json answer;
        try {
            if (request.is_discarded()) throw std::invalid_argument("not a JSON object: " + line.substr(0, 80));
            answer = score_trial(request);
        } catch (const std::exception& e) {
            ++errors;
            answer = {{"id", request.is_object() ? request.value("id", json()) : json()}, {"error", e.what()}};
        }
        out << answer.dump(-1, ' ', false, json::error_handler_t::replace) << '\n' << std::flush;
    }
    return errors;
}

}  // namespace troupe::run
