#include "trial_runner.hpp"

#include "child_process.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

namespace troupe::run {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string prepare_world(const TrialSpec& spec, const std::string& dir, std::vector<std::string>& robot_names) {
    YAML::Node world = YAML::LoadFile(spec.world);
    robot_names.clear();
    if (spec.robots > 0) {
        // N robots on the start line: the x and heading of the world's first
        // robot, spread in y over the world's robots' span (widened for more),
        // in further columns toward the arena's centre when one is full.
        const YAML::Node old = world["robots"];
        const double width = world["arena"]["width_m"].as<double>();
        const double height = world["arena"]["height_m"].as<double>();
        double x0 = width - 0.75, heading = 180, y_lo = height * 0.3, y_hi = height * 0.7;
        if (old.IsSequence() && old.size() > 0) {
            x0 = old[0]["x_m"].as<double>();
            heading = old[0]["heading_deg"] ? old[0]["heading_deg"].as<double>() : 0.0;
            y_lo = y_hi = old[0]["y_m"].as<double>();
            for (const auto& r : old) {
                y_lo = std::min(y_lo, r["y_m"].as<double>());
                y_hi = std::max(y_hi, r["y_m"].as<double>());
            }
        }
        const double spacing = 0.45, margin = 0.4;
        const int per_column = std::max(1, static_cast<int>((height - 2 * margin) / spacing) + 1);
        YAML::Node robots(YAML::NodeType::Sequence);
        for (int i = 0; i < spec.robots; ++i) {
            const int column = i / per_column, row = i % per_column;
            const int in_column = std::min(per_column, spec.robots - column * per_column);
            const double span = std::max(y_hi - y_lo, spacing * (in_column - 1));
            const double mid = std::clamp((y_lo + y_hi) / 2, margin + span / 2, height - margin - span / 2);
            YAML::Node r;
            r["name"] = "robot" + std::to_string(i);
            r["x_m"] = x0 + (heading > 90 && heading < 270 ? -1 : 1) * 0.5 * column;
            r["y_m"] = in_column == 1 ? mid : mid - span / 2 + span * row / (in_column - 1);
            r["heading_deg"] = heading;
            robots.push_back(r);
        }
        world["robots"] = robots;
    }
    if (spec.time_limit_s > 0) world["time_limit_s"] = spec.time_limit_s;
    for (const auto& r : world["robots"]) robot_names.push_back(r["name"].as<std::string>());
    if (spec.robots == 0 && spec.time_limit_s <= 0) return spec.world;
    const std::string path = (fs::path(dir) / "world.yaml").string();
    std::ofstream(path) << "# " << spec.world << " with " << spec.robots << " robots / time limit overridden by troupe-run\n"
                        << world << "\n";
    return path;
}

namespace {

// troupe-robot exits 4 when the server falls silent. After a trial that ended
// well that only means it missed the server's goodbye; it is a failure when
// the server had detached that robot during the trial.
bool was_detached(const std::string& results_path, const std::string& robot) {
    std::ifstream in(results_path);
    const nlohmann::json r = nlohmann::json::parse(in, nullptr, false);
    return r.is_discarded() || !r.contains("robot_detaches") || r["robot_detaches"].value(robot, 0) > 0;
}

}  // namespace

TrialOutcome run_trial(const TrialSpec& spec, const std::string& dir, const TrialOptions& opt, const std::atomic<bool>& stop) {
    fs::create_directories(dir);
    const std::string log = (fs::path(dir) / "trial.log").string();
    const std::string results = (fs::path(dir) / "results.json").string();
    TrialOutcome outcome;
    std::vector<std::string> names;
    std::string world;
    try {
        world = prepare_world(spec, dir, names);
    } catch (const std::exception& e) {
        outcome.reason = std::string("cannot prepare the world: ") + e.what();
    }

    std::vector<int> robot_codes;
    int server_code = -1;
    if (outcome.reason.empty()) {
        Process server({opt.bin_dir + "/troupe-server", world, "--seed", std::to_string(spec.seed), "--results", results,
                        "--lcm-url", opt.lcm_url, "--quiet", "--status-every", "50", "--snapshot-every", "0"},
                       log);
        std::vector<std::unique_ptr<Process>> robots;
        for (const std::string& name : names) {
            std::vector<std::string> args{opt.bin_dir + "/troupe-robot", "--robot", name, "--algorithm", spec.algorithm,
                                          "--seed", std::to_string(spec.seed), "--lcm-url", opt.lcm_url, "--no-state"};
            if (!spec.params.empty()) args.insert(args.end(), {"--params", spec.params});
            robots.push_back(std::make_unique<Process>(args, log));
        }
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(opt.timeout_s);
        bool timed_out = false;
        while (server.running()) {
            if (stop) break;
            if (std::chrono::steady_clock::now() > deadline) { timed_out = true; break; }
            std::this_thread::sleep_for(20ms);
        }
        if (server.running()) {
            server.kill(SIGTERM);  // writes its results, marked incomplete
            if (server.wait_for(5s) < 0) server.kill_group(SIGKILL);
        }
        server_code = server.wait_for(5s);
        for (auto& r : robots) {
            int code = r->wait_for(3s);
            if (code < 0) { r->kill_group(SIGKILL); code = r->wait_for(2s); }
            robot_codes.push_back(code);
        }
        if (stop) outcome.reason = "interrupted";
        else if (timed_out) outcome.reason = "timed out after " + std::to_string(static_cast<int>(opt.timeout_s)) + " s";
        else if (server_code != 0) outcome.reason = "troupe-server exited with status " + std::to_string(server_code);
        else
            for (std::size_t i = 0; i < robot_codes.size(); ++i)
                if (robot_codes[i] != 0 && !(robot_codes[i] == 4 && !was_detached(results, names[i])))
                    outcome.reason += (outcome.reason.empty() ? "" : "; ") + std::string("troupe-robot ") + names[i] +
                                      (robot_codes[i] > 128 ? " died of signal " + std::to_string(robot_codes[i] - 128)
                                                            : " exited with status " + std::to_string(robot_codes[i]));
        if (outcome.reason.empty() && !fs::exists(results)) outcome.reason = "no results file";
    }
    outcome.ok = outcome.reason.empty();

    nlohmann::json meta = {{"key", spec.key},       {"index", spec.index},   {"world", spec.world},
                           {"world_name", spec.world_name}, {"algorithm", spec.algorithm},
                           {"params", spec.params}, {"trial", spec.trial},   {"seed", spec.seed},
                           {"robots", names.size()}, {"status", outcome.ok ? "ok" : "failed"},
                           {"reason", outcome.reason}, {"server_exit", server_code}, {"robot_exits", robot_codes}};
    const std::string meta_path = (fs::path(dir) / "trial.json").string();
    std::ofstream(meta_path + ".tmp") << meta.dump(2) << "\n";
    fs::rename(meta_path + ".tmp", meta_path);
    return outcome;
}

}  // namespace troupe::run
