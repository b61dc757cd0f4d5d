#include "trial_runner.hpp"

#include "atomic_file.hpp"
#include "child_process.hpp"
#include "exit_status.hpp"
#include "hash.hpp"
#include "inprocess_trial.hpp"
#include "params.hpp"
#include "results_writer.hpp"
#include "world_loader.hpp"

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

// troupe-robot exits kExitServerSilent when the server falls silent. After a
// trial that ended well that only means it missed the server's goodbye; it is
// a failure when the server had detached that robot during the trial.
bool was_detached(const std::string& results_path, const std::string& robot) {
    std::ifstream in(results_path);
    const nlohmann::json r = nlohmann::json::parse(in, nullptr, false);
    return r.is_discarded() || !r.contains("robot_detaches") || r["robot_detaches"].value(robot, 0) > 0;
}

struct EngineResult {
    std::string reason;  // "" when the trial ran and reported
    nlohmann::json exits = nlohmann::json::object();  // process exit statuses (lcm)
};

EngineResult run_over_lcm(const TrialSpec& spec, const std::string& world, const std::vector<std::string>& names,
                          const std::string& dir, const RunOptions& opt, const std::atomic<bool>& stop) {
    const std::string log = (fs::path(dir) / "trial.log").string();
    const std::string results = (fs::path(dir) / "results.json").string();
    EngineResult out;
    const std::string log_file = (fs::path(dir) / kTrialLogFile).string();
    std::vector<std::string> server_args{opt.bin_dir + "/troupe-server", world, "--seed", std::to_string(spec.seed),
                                         "--results", results, "--lcm-url", opt.lcm_url, "--quiet", "--status-every", "50",
                                         "--snapshot-every", "0"};
    // Recording: the server writes what it sends and receives, so no datagram is missing from the log.
    if (opt.record) server_args.insert(server_args.end(), {"--record", log_file});
    Process server(server_args, log);
    std::vector<std::unique_ptr<Process>> robots;
    for (const std::string& name : names) {
        std::vector<std::string> args{opt.bin_dir + "/troupe-robot", "--robot", name, "--algorithm", spec.algorithm,
                                      "--seed", std::to_string(spec.seed), "--lcm-url", opt.lcm_url};
        if (!opt.record) args.push_back("--no-state");  // STATE is for watching and recording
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
        server.kill(SIGTERM);  // writes its results, marked interrupted
        if (server.wait_for(5s) < 0) server.kill_group(SIGKILL);
    }
    const int server_code = server.wait_for(5s);
    std::vector<int> robot_codes;
    for (auto& r : robots) {
        int code = r->wait_for(3s);
        if (code < 0) { r->kill_group(SIGKILL); code = r->wait_for(2s); }
        robot_codes.push_back(code);
    }
    out.exits = {{"server", server_code}, {"robots", robot_codes}};
    if (stop) out.reason = "interrupted";
    else if (timed_out) out.reason = "timed out after " + std::to_string(static_cast<int>(opt.timeout_s)) + " s";
    else if (server_code != kExitOk) out.reason = "troupe-server exited with status " + std::to_string(server_code);
    else
        for (std::size_t i = 0; i < robot_codes.size(); ++i)
            if (robot_codes[i] != kExitOk && !(robot_codes[i] == kExitServerSilent && !was_detached(results, names[i])))
                out.reason += (out.reason.empty() ? "" : "; ") + std::string("troupe-robot ") + names[i] +
                              (robot_codes[i] > 128 ? " died of signal " + std::to_string(robot_codes[i] - 128)
                                                    : " exited with status " + std::to_string(robot_codes[i]));
    return out;
}

EngineResult run_in_process(const TrialSpec& spec, const std::string& world_path, const std::string& dir,
                            const RunOptions& opt, const std::atomic<bool>& stop) {
    EngineResult out;
    try {
        const WorldDef world = load_world_file(world_path);
        const client::ControllerParams params = spec.params.empty() ? client::ControllerParams{} : client::load_params_file(spec.params);
        InProcessTrial trial(world, spec.algorithm, spec.seed, params);
        // In process there is no server to choose a nonce: the recording's trial id follows from the seed.
        std::unique_ptr<TrialRecorder> recorder;
        if (opt.record) {
            const auto id = static_cast<std::int64_t>(fnv1a64("trial-id/" + std::to_string(spec.seed)) >> 1) | 1;
            recorder = std::make_unique<TrialRecorder>((fs::path(dir) / kTrialLogFile).string(), "TROUPE", id);
            trial.record(*recorder);
        }
        const auto started = std::chrono::steady_clock::now();
        const auto deadline = started + std::chrono::duration<double>(opt.timeout_s);
        while (!trial.trial().finished()) {
            if (stop) { trial.trial().end(TrialEnd::Interrupted); out.reason = "interrupted"; break; }
            if (std::chrono::steady_clock::now() > deadline) {
                trial.trial().end(TrialEnd::Interrupted);
                out.reason = "timed out after " + std::to_string(static_cast<int>(opt.timeout_s)) + " s";
                break;
            }
            trial.run(trial.trial().step_index() + 2000);
        }
        TrialInfo info;
        info.world_file = world_path;
        info.world_hash = world_file_hash(world_path);
        info.mode = "inprocess";
        info.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        info.stepping_wall_time_s = info.wall_time_s;
        write_file_atomically((fs::path(dir) / "results.json").string(), results_json(trial.trial(), info));
    } catch (const std::exception& e) {
        out.reason = e.what();
        std::ofstream((fs::path(dir) / "trial.log").string(), std::ios::app) << "troupe-run: " << e.what() << "\n";
    }
    return out;
}

void write_record(const TrialSpec& spec, const std::string& dir, const std::string& engine, std::size_t robots,
                  const TrialOutcome& outcome, const nlohmann::json& exits) {
    const nlohmann::json meta = {{"key", spec.key},       {"index", spec.index},   {"world", spec.world},
                                 {"world_name", spec.world_name}, {"algorithm", spec.algorithm},
                                 {"params", spec.params}, {"trial", spec.trial},   {"seed", spec.seed},
                                 {"robots", robots},      {"engine", engine},
                                 {"status", outcome.ok ? "ok" : "failed"}, {"reason", outcome.reason},
                                 {"exits", exits}};
    write_file_atomically((fs::path(dir) / "trial.json").string(), meta.dump(2) + "\n");
}

}  // namespace

void record_failed_trial(const TrialSpec& spec, const std::string& dir, const std::string& engine, const std::string& reason) {
    write_record(spec, dir, engine, static_cast<std::size_t>(spec.team_size), {false, reason}, nlohmann::json::object());
}

TrialOutcome run_trial(const TrialSpec& spec, const std::string& dir, const RunOptions& opt, const std::atomic<bool>& stop) {
    fs::create_directories(dir);
    TrialOutcome outcome;
    std::vector<std::string> names;
    std::string world;
    EngineResult result;
    try {
        world = prepare_world(spec, dir, names);
    } catch (const std::exception& e) {
        result.reason = std::string("cannot prepare the world: ") + e.what();
    }
    if (result.reason.empty())
        result = opt.engine == "inprocess" ? run_in_process(spec, world, dir, opt, stop)
                                           : run_over_lcm(spec, world, names, dir, opt, stop);
    outcome.reason = result.reason;
    if (outcome.reason.empty() && !fs::exists(fs::path(dir) / "results.json")) outcome.reason = "no results file";
    outcome.ok = outcome.reason.empty();

    write_record(spec, dir, opt.engine, names.size(), outcome, result.exits);
    return outcome;
}

}  // namespace troupe::run
