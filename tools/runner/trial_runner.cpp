#include "trial_runner.hpp"

#include "atomic_file.hpp"
#include "channels.hpp"
#include "child_process.hpp"
#include "exit_status.hpp"
#include "hash.hpp"
#include "lcm_lanes.hpp"
#include "inprocess_trial.hpp"
#include "message_auth.hpp"
#include "number_keys.hpp"
#include "params.hpp"
#include "receive.hpp"
#include "resim_recording.hpp"
#include "results_writer.hpp"
#include "strict_yaml.hpp"
#include "stage_world.hpp"
#include "worker_pool.hpp"
#include "world_loader.hpp"

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <troupe_lcm/trial_status_t.hpp>
#include <troupe_lcm/world_event_t.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <sys/mman.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

namespace troupe::run {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

// What a trial of the runner shows its observers, on either engine: troupe-server is told it
// on its command line, an in-process recording's feed takes it itself (server/io/trial_feed.hpp).
// STATUS every 50 steps; no WORLD on the network (a recording has one of every step).
constexpr FeedSchedule kObserverFeed{50, 0, 0.0};

// Sets a dotted key ("robot.max_speed_mps") in a YAML mapping, written as the shortest exact text.
void set_dotted(YAML::Node root, const std::string& key, double value) {
    YAML::Node n = root;
    std::string rest = key;
    for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
        YAML::Node child = n[rest.substr(0, dot)];
        if (!child.IsMap()) {
            n[rest.substr(0, dot)] = YAML::Node(YAML::NodeType::Map);
            child = n[rest.substr(0, dot)];
        }
        n.reset(child);
        rest = rest.substr(dot + 1);
    }
    n[rest] = YAML::Load(number_text_exact(value));
}

}  // namespace

std::string params_as_run(const TrialSpec& spec) {
    bool any = false;
    for (const Setting& s : spec.settings) any = any || !is_world_setting(s.key);
    if (!any) return "";
    YAML::Node params = spec.params.empty() ? YAML::Node(YAML::NodeType::Map) : load_config_file<client::ParamsFileError>(spec.params, "parameter file");
    if (!params.IsMap()) params = YAML::Node(YAML::NodeType::Map);
    for (const Setting& s : spec.settings)
        if (!is_world_setting(s.key)) set_dotted(params, s.key, s.value);
    std::ostringstream out;
    out << "# " << (spec.params.empty() ? "the default parameters" : spec.params) << " as troupe-run ran them"
        << (spec.reading.empty() ? "" : " (reading " + spec.reading + ")") << "\n"
        << params << "\n";
    return out.str();
}

WorldDef world_of(const TrialSpec& spec, std::vector<std::string>& robot_names) {
    const std::string text = world_as_run(spec, robot_names);
    return text.empty() ? load_world_file(spec.world) : load_world_text(text, spec.world);
}

client::ControllerParams params_of(const TrialSpec& spec) {
    const std::string text = params_as_run(spec);
    if (!text.empty()) return client::load_params_text(text, spec.params.empty() ? "the default parameters" : spec.params);
    return spec.params.empty() ? client::ControllerParams{} : client::load_params_file(spec.params);
}

std::string prepare_params(const TrialSpec& spec, const std::string& dir) {
    const std::string text = params_as_run(spec);
    if (text.empty()) return spec.params;
    const std::string path = (fs::path(dir) / "params.yaml").string();
    std::ofstream(path) << text;
    return path;
}

std::string world_as_run(const TrialSpec& spec, std::vector<std::string>& robot_names) {
    // A Stage world (docs/STAGE.md) is converted in memory first; the rest edits its YAML alike.
    YAML::Node world = is_stage_world_path(spec.world) ? parse_strict_yaml<WorldFileError>(stage_world_yaml(spec.world), spec.world)
                                                      : load_config_file<WorldFileError>(spec.world, "world file");
    robot_names.clear();
    // A floor plan's image is relative to the world file's folder: as run from the trial's folder, it is named in full;
    // and a world without an arena has the plan's extent (docs/WORLDS.md "Floor plans").
    if (YAML::Node plan = world["floor_plan"]; plan.IsMap()) {
        if (const YAML::Node image = plan["image"]; image.IsScalar() && fs::path(image.Scalar()).is_relative())
            plan["image"] = fs::absolute(fs::path(spec.world).parent_path() / image.Scalar()).lexically_normal().string();
        if (!world["arena"] && plan["size_m"].IsSequence() && plan["size_m"].size() == 2) {
            const YAML::Node origin = plan["origin_m"];
            const bool has_origin = origin.IsSequence() && origin.size() == 2;
            YAML::Node arena;
            arena["width_m"] = plan["size_m"][0].as<double>() + (has_origin ? origin[0].as<double>() : 0.0);
            arena["height_m"] = plan["size_m"][1].as<double>() + (has_origin ? origin[1].as<double>() : 0.0);
            world["arena"] = arena;
        }
    }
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
        // Room for the widest robot model: 0.45 m apart for the study's 0.15 m bodies.
        double widest_m = world["robot"] && world["robot"]["radius_m"] ? world["robot"]["radius_m"].as<double>() : 0.15;
        if (const YAML::Node models = world["robot_models"]; models.IsSequence())
            for (const auto& m : models)
                if (m["radius_m"]) widest_m = std::max(widest_m, m["radius_m"].as<double>());
        const double spacing = std::max(0.45, 2 * widest_m + 0.15), margin = std::max(0.4, widest_m + 0.25);
        const double column_step = std::max(0.5, 2 * widest_m + 0.2);
        const int per_column = std::max(1, static_cast<int>((height - 2 * margin) / spacing) + 1);
        YAML::Node robots(YAML::NodeType::Sequence);
        for (int i = 0; i < spec.robots; ++i) {
            const int column = i / per_column, row = i % per_column;
            const int in_column = std::min(per_column, spec.robots - column * per_column);
            const double span = std::max(y_hi - y_lo, spacing * (in_column - 1));
            const double mid = std::clamp((y_lo + y_hi) / 2, margin + span / 2, height - margin - span / 2);
            YAML::Node r;
            r["name"] = "robot" + std::to_string(i);
            r["x_m"] = x0 + (heading > 90 && heading < 270 ? -1 : 1) * column_step * column;
            r["y_m"] = in_column == 1 ? mid : mid - span / 2 + span * row / (in_column - 1);
            r["heading_deg"] = heading;
            // A team of mixed models keeps its mix: robot i is of the model of the world's robot i mod N.
            if (old.IsSequence() && old.size() > 0)
                if (const YAML::Node model = old[static_cast<std::size_t>(i) % old.size()]["model"]; model) r["model"] = model;
            robots.push_back(r);
        }
        world["robots"] = robots;
    }
    if (spec.time_limit_s > 0) world["time_limit_s"] = spec.time_limit_s;
    if (!spec.events_yaml.empty()) {
        // The world's events and the experiment's, as one list in time order (by step; a tie keeps the world's first).
        const double dt = world["time_step_s"] ? world["time_step_s"].as<double>() : 0.1;
        auto step_of = [dt](const YAML::Node& e) {
            return e["at_step"] ? e["at_step"].as<double>() : std::round(e["at_s"].as<double>() / dt);
        };
        std::vector<YAML::Node> all;
        if (world["events"] && world["events"].IsSequence())
            for (const auto& e : world["events"]) all.push_back(e);
        for (const auto& e : YAML::Load(spec.events_yaml)) all.push_back(e);
        // Sorted by index: a YAML::Node is a handle, and assigning one (as a sort would) rewrites what it points to.
        std::vector<std::size_t> order(all.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return step_of(all[a]) < step_of(all[b]); });
        YAML::Node merged(YAML::NodeType::Sequence);
        for (std::size_t i : order) merged.push_back(all[i]);
        world["events"] = merged;
    }
    bool world_settings = false;
    for (const Setting& s : spec.settings)
        if (is_world_setting(s.key)) {
            set_dotted(world, s.key, s.value);
            world_settings = true;
        }
    if (spec.layout != kOwnLayout) {
        if (!world["pucks"]["grid"].IsDefined()) throw std::invalid_argument("a layout needs a world whose pucks are a grid (pucks.grid)");
        world["pucks"]["shuffle_seed"] = spec.layout;
    }
    for (const auto& r : world["robots"]) robot_names.push_back(r["name"].as<std::string>());
    if (spec.robots == 0 && spec.time_limit_s <= 0 && spec.events_yaml.empty() && !world_settings && spec.layout == kOwnLayout)
        return "";
    std::ostringstream out;
    out << "# " << spec.world << " as troupe-run ran it (team, time limit, events, reading or layout set by the experiment)\n"
        << world << "\n";
    return out.str();
}

std::string prepare_world(const TrialSpec& spec, const std::string& dir, std::vector<std::string>& robot_names) {
    const std::string text = world_as_run(spec, robot_names);
    if (text.empty()) return spec.world;
    const std::string path = (fs::path(dir) / "world.yaml").string();
    std::ofstream(path) << text;
    return path;
}

namespace {

// Writes the trial's progress file at most twice a wall-clock second.
class ProgressFile {
public:
    explicit ProgressFile(const std::string& dir) : path_((fs::path(dir) / kTrialProgressFile).string()) {}
    ~ProgressFile() {
        std::error_code ignored;
        fs::remove(path_, ignored);
    }
    ProgressFile(const ProgressFile&) = delete;
    ProgressFile& operator=(const ProgressFile&) = delete;

    void reached(double sim_time_s) {
        const auto now = std::chrono::steady_clock::now();
        if (now < next_) return;
        next_ = now + 500ms;
        try {
            write_file_atomically(path_, nlohmann::json{{"sim_time_s", sim_time_s}}.dump() + "\n");
        } catch (const std::exception&) {
            // Progress is for the eye only: a full disk must not end the trial.
        }
    }

private:
    std::string path_;
    std::chrono::steady_clock::time_point next_{};
};

// The simulated time of the server's STATUS, for the progress file.
struct StatusListener {
    ProgressFile* progress;
    void on_status(const lcm::ReceiveBuffer* rbuf, const std::string&) {
        troupe_lcm::trial_status_t s{};
        if (decode_message(rbuf, s) && std::isfinite(s.sim_time_s) && s.sim_time_s >= 0) progress->reached(s.sim_time_s);
    }
};

// troupe-robot exits kExitServerSilent when the server falls silent. After a
// trial that ended well that only means it missed the server's goodbye; it is
// a failure when the server had detached that robot during the trial.
bool was_detached(const std::string& results_path, const std::string& robot) {
    std::ifstream in(results_path);
    const nlohmann::json r = nlohmann::json::parse(in, nullptr, false);
    return r.is_discarded() || !r.contains("robot_detaches") || r["robot_detaches"].value(robot, 0) > 0;
}

// The trial's secret where its processes read it. Here, in memory (a memfd)
// that the server and robots inherit and read as /proc/self/fd/N: no file on
// disk, and the secret is gone once every process holding it is, however
// troupe-run ends. Through a launcher the robots may run on other hosts, so the
// secret is a file in the trial folder (owner-only), removed at the trial's end.
class SecretForChildren {
public:
    SecretForChildren() = default;
    SecretForChildren(SecretForChildren&& other) noexcept { *this = std::move(other); }
    SecretForChildren& operator=(SecretForChildren&& other) noexcept {
        std::swap(fd_, other.fd_);
        std::swap(path_, other.path_);
        std::swap(file_, other.file_);
        return *this;
    }
    ~SecretForChildren() {
        if (fd_ >= 0) ::close(fd_);
        std::error_code ignored;
        if (!file_.empty()) fs::remove(file_, ignored);
    }

    static SecretForChildren in_memory() {
        SecretForChildren s;
        s.fd_ = ::memfd_create("troupe-trial-secret", MFD_CLOEXEC);
        if (s.fd_ < 0) throw std::runtime_error(std::string("cannot create the trial's secret in memory: ") + std::strerror(errno));
        const std::string text = TrialSecret::fresh_text();
        if (::fchmod(s.fd_, S_IRUSR | S_IWUSR) != 0 || ::write(s.fd_, text.data(), text.size()) != static_cast<ssize_t>(text.size()))
            throw std::runtime_error(std::string("cannot write the trial's secret in memory: ") + std::strerror(errno));
        s.path_ = "/proc/self/fd/" + std::to_string(s.fd_);
        return s;
    }
    static SecretForChildren on_disk(const std::string& path) {
        SecretForChildren s;
        s.file_ = path;  // removed however the trial ends, even when writing it failed half way
        TrialSecret::write_fresh(path);
        s.path_ = path;
        return s;
    }

    // What --secret-file names in the server's and robots' command lines.
    const std::string& path() const { return path_; }
    // The descriptors those processes must inherit.
    std::vector<int> inherit() const { return fd_ >= 0 ? std::vector<int>{fd_} : std::vector<int>{}; }

private:
    int fd_ = -1;
    std::string path_;
    std::string file_;
};

struct EngineResult {
    std::string reason;  // "" when the trial ran and reported
    nlohmann::json exits = nlohmann::json::object();  // process exit statuses (lcm)
};

// The robot processes of one trial over LCM, started and killed as the
// trial's world events say (the server announces each on <prefix>/EVENT).
class RobotProcesses {
public:
    RobotProcesses(const TrialSpec& spec, const RunOptions& opt, std::string log, const SecretForChildren& secret)
        : spec_(spec), opt_(opt), log_(std::move(log)), secret_(secret) {}

    void start(const std::string& name) {
        // Each process on its own data lane (common/lcm_lanes.hpp): it hears only its own readings.
        const int lane = static_cast<int>(processes_.size()) % kMaxDataLanes;
        std::vector<std::string> args{opt_.bin_dir + "/troupe-robot", "--robot", name, "--algorithm", spec_.algorithm,
                                      "--seed", std::to_string(spec_.seed), "--lcm-url", opt_.lcm_url,
                                      "--data-lane", std::to_string(lane), "--secret-file", secret_.path()};
        if (!opt_.record || opt_.record_format == "resim") args.push_back("--no-state");  // STATE is for watching and recording (a re-simulation makes its own)
        if (!spec_.params.empty()) args.insert(args.end(), {"--params", spec_.params});
        if (!opt_.launcher.empty()) {
            const std::string host = opt_.hosts.empty() ? "" : opt_.hosts[processes_.size() % opt_.hosts.size()];
            args = {"/bin/sh", "-c", launch_command(opt_.launcher, host, args)};
        }
        processes_.push_back({name, std::make_unique<Process>(args, log_, secret_.inherit()), false, -1});
    }

    void on_event(const lcm::ReceiveBuffer* rbuf, const std::string&) {
        troupe_lcm::world_event_t e{};
        if (!decode_message(rbuf, e) || !e.applied) return;
        using WE = troupe_lcm::world_event_t;
        const bool killed = e.kind == WE::ROBOT_FAIL && e.mode == WE::MODE_KILL;
        const bool starts = e.kind == WE::ROBOT_JOIN || (e.kind == WE::ROBOT_RECOVER && e.mode == WE::MODE_KILL);
        if (killed)
            for (Entry& p : processes_)
                if (p.name == e.header.robot && !p.killed) {
                    p.killed = true;  // its death is the event's: its exit is no failure
                    p.process->kill_group(SIGKILL);
                }
        if (starts) start(e.header.robot);
    }

    // Waits for every process; the reasons of those that failed.
    std::string finish(const std::string& results_path, nlohmann::json& exits) {
        std::string reason;
        exits = nlohmann::json::array();
        for (Entry& p : processes_) {
            p.code = p.process->wait_for(3s);
            if (p.code < 0) { p.process->kill_group(SIGKILL); p.code = p.process->wait_for(2s); }
            exits.push_back({{"robot", p.name}, {"status", p.code}, {"killed_by_event", p.killed}});
            if (p.killed || p.code == kExitOk || (p.code == kExitServerSilent && !was_detached(results_path, p.name))) continue;
            reason += (reason.empty() ? "" : "; ") + std::string("troupe-robot ") + p.name +
                      (p.code > 128 ? " died of signal " + std::to_string(p.code - 128) : " exited with status " + std::to_string(p.code));
        }
        return reason;
    }

private:
    struct Entry {
        std::string name;
        std::unique_ptr<Process> process;
        bool killed;
        int code;
    };
    const TrialSpec& spec_;
    const RunOptions& opt_;
    std::string log_;
    const SecretForChildren& secret_;
    std::vector<Entry> processes_;
};

// Whether the world's events start or kill robot processes (a robot that joins, or is killed).
bool needs_processes(const std::string& world_path) {
    try {
        for (const WorldEvent& e : load_world_file(world_path).events)
            if (e.kind == EventKind::RobotJoin || (e.kind == EventKind::RobotFail && e.mode == FailMode::Kill)) return true;
    } catch (const std::exception&) {
        // The server reports a bad world file itself.
    }
    return false;
}

EngineResult run_over_lcm(const TrialSpec& spec, const std::string& world, const std::vector<std::string>& names,
                          const std::string& dir, const RunOptions& opt, const std::atomic<bool>& stop) {
    const std::string log = (fs::path(dir) / "trial.log").string();
    const std::string results = (fs::path(dir) / "results.json").string();
    EngineResult out;
    // A fresh secret for every trial: only its own server and robots can act on it (docs/PROTOCOL.md, "Authentication").
    SecretForChildren secret;
    try {
        secret = opt.launcher.empty() ? SecretForChildren::in_memory() : SecretForChildren::on_disk((fs::path(dir) / kTrialSecretFile).string());
    } catch (const std::exception& e) {
        out.reason = e.what();
        return out;
    }
    RobotProcesses robots(spec, opt, log, secret);
    // Listening on the trial's base port only (its lanes carry the readings and commands):
    // the server's STATUS every 50 steps for the progress file, and the world events that
    // start or kill a robot process (before anything can happen).
    ProgressFile progress(dir);
    StatusListener status{&progress};
    auto lcm = std::make_unique<lcm::LCM>(opt.lcm_url);
    if (!lcm->good()) {
        out.reason = "cannot open LCM at '" + opt.lcm_url + "'";
        return out;
    }
    const Channels channels;  // the server below is on the default prefix: each trial has a port of its own
    lcm->subscribe(channels.status(), &StatusListener::on_status, &status);
    if (needs_processes(world)) lcm->subscribe(channels.event(), &RobotProcesses::on_event, &robots);
    const std::string log_file = (fs::path(dir) / trial_log_file(opt)).string();
    std::vector<std::string> server_args{opt.bin_dir + "/troupe-server", world, "--seed", std::to_string(spec.seed),
                                         "--results", results, "--lcm-url", opt.lcm_url, "--quiet", "--status-every", std::to_string(kObserverFeed.status_every),
                                         "--snapshot-every", std::to_string(kObserverFeed.snapshot_every), "--secret-file", secret.path()};
    // Recording: the server writes what it sends and receives, so no datagram is missing from the log.
    if (opt.record) server_args.insert(server_args.end(), {"--record", log_file});
    // A re-simulation recording keeps the inputs alone: its replay runs the robots' controllers again.
    if (opt.record && opt.record_format == "resim") {
        server_args.insert(server_args.end(), {"--record-robots", spec.algorithm});
        if (!spec.params.empty()) server_args.insert(server_args.end(), {"--record-params", spec.params});
    }
    server_args.insert(server_args.end(), {"--threads", std::to_string(opt.threads > 0 ? opt.threads : 1)});
    if (opt.spin_us > 0) server_args.insert(server_args.end(), {"--spin-us", std::to_string(opt.spin_us)});
    Process server(server_args, log, secret.inherit());
    for (const std::string& name : names) robots.start(name);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(opt.timeout_s);
    bool timed_out = false;
    while (server.running()) {
        if (stop) break;
        if (std::chrono::steady_clock::now() > deadline) { timed_out = true; break; }
        lcm->handleTimeout(20);
    }
    if (server.running()) {
        server.kill(SIGTERM);  // writes its results, marked interrupted
        if (server.wait_for(5s) < 0) server.kill_group(SIGKILL);
    }
    const int server_code = server.wait_for(5s);
    nlohmann::json robot_exits;
    const std::string robot_failures = robots.finish(results, robot_exits);
    out.exits = {{"server", server_code}, {"robots", robot_exits}};
    if (stop) out.reason = "interrupted";
    else if (timed_out) out.reason = "timed out after " + std::to_string(static_cast<int>(opt.timeout_s)) + " s";
    else if (server_code != kExitOk) out.reason = "troupe-server exited with status " + std::to_string(server_code);
    else out.reason = robot_failures;
    return out;
}

EngineResult run_in_process(const TrialSpec& spec, const std::string& world_path, const std::string& dir,
                            const RunOptions& opt, const std::atomic<bool>& stop) {
    EngineResult out;
    try {
        const WorldDef world = load_world_file(world_path);
        const client::ControllerParams params = spec.params.empty() ? client::ControllerParams{} : client::load_params_file(spec.params);
        InProcessTrial trial(world, spec.algorithm, spec.seed, params);
        trial.trial().sim().set_threads(opt.threads > 0 ? opt.threads : machine_threads());
        // In process there is no server to choose a nonce: the recording's trial id follows from the seed.
        std::unique_ptr<TrialRecorder> recorder;
        std::unique_ptr<ResimRecorder> resim;
        const auto id = static_cast<std::int64_t>(fnv1a64("trial-id/" + std::to_string(spec.seed)) >> 1) | 1;
        const std::string log_path = (fs::path(dir) / trial_log_file(opt)).string();
        if (opt.record && opt.record_format == "resim") {
            ResimHeader h = ResimHeader::of_trial(world, world_path, spec.seed, spec.algorithm, spec.params);
            h.trial_id = id;
            h.feed = kObserverFeed;
            resim = std::make_unique<ResimRecorder>(log_path, std::move(h));
            resim->watch(trial.trial());
        } else if (opt.record) {
            recorder = std::make_unique<TrialRecorder>(log_path, std::string(kDefaultChannelPrefix), id, kObserverFeed);
            trial.record(*recorder);
        }
        const auto started = std::chrono::steady_clock::now();
        const auto deadline = started + std::chrono::duration<double>(opt.timeout_s);
        ProgressFile progress(dir);
        while (!trial.trial().finished()) {
            progress.reached(trial.trial().sim().sim_time_s());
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

nlohmann::json settings_json(const TrialSpec& spec) {
    nlohmann::json out = nlohmann::json::object();
    for (const Setting& s : spec.settings) out[s.key] = s.value;
    return out;
}

void write_record(const TrialSpec& spec, const std::string& dir, const std::string& engine, std::size_t robots,
                  const TrialOutcome& outcome, const nlohmann::json& exits) {
    const nlohmann::json meta = {{"key", spec.key},       {"index", spec.index},   {"world", spec.world},
                                 {"world_name", spec.world_name}, {"algorithm", spec.algorithm},
                                 {"params", spec.params}, {"trial", spec.trial},   {"seed", spec.seed},
                                 {"condition", spec.condition},
                                 {"reading", spec.reading}, {"settings", settings_json(spec)},
                                 {"layout", layout_name(spec.layout)},
                                 {"robots", robots},      {"engine", engine},
                                 {"status", outcome.ok ? "ok" : "failed"}, {"reason", outcome.reason},
                                 {"exits", exits}};
    write_file_atomically((fs::path(dir) / "trial.json").string(), meta.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace

namespace {

std::string shell_quoted(const std::string& arg) {
    std::string q = "'";
    for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

void replace_all(std::string& text, const std::string& what, const std::string& with) {
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + with.size()))
        text.replace(at, what.size(), with);
}

}  // namespace

std::string launch_command(const std::string& launcher, const std::string& host, const std::vector<std::string>& command) {
    std::string line;
    for (const std::string& a : command) line += (line.empty() ? "" : " ") + shell_quoted(a);
    std::string out = launcher;
    replace_all(out, "{host}", host);
    replace_all(out, "{command}", line);
    return out;
}

std::string check_launcher(const std::string& launcher, const std::vector<std::string>& hosts) {
    if (launcher.empty()) return hosts.empty() ? "" : "--hosts needs --launcher (how to start a process on a host)";
    if (launcher.find("{command}") == std::string::npos) return "--launcher must contain {command}";
    if (launcher.find("{host}") != std::string::npos && hosts.empty()) return "--launcher uses {host}: give --hosts";
    return "";
}

double read_trial_progress_s(const std::string& dir) {
    std::ifstream in(fs::path(dir) / kTrialProgressFile);
    if (!in) return 0;
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("sim_time_s") || !j["sim_time_s"].is_number()) return 0;
    const double s = j["sim_time_s"].get<double>();
    return std::isfinite(s) && s > 0 ? s : 0;
}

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
    // The engines see the parameter file as run (the reading's keys set); the record names the experiment's.
    TrialSpec as_run = spec;
    if (result.reason.empty()) {
        try {
            as_run.params = prepare_params(spec, dir);
        } catch (const std::exception& e) {
            result.reason = std::string("cannot prepare the parameters: ") + e.what();
        }
    }
    if (result.reason.empty())
        result = opt.engine == "inprocess" ? run_in_process(as_run, world, dir, opt, stop)
                                           : run_over_lcm(as_run, world, names, dir, opt, stop);
    outcome.reason = result.reason;
    if (outcome.reason.empty() && !fs::exists(fs::path(dir) / "results.json")) outcome.reason = "no results file";
    outcome.ok = outcome.reason.empty();

    write_record(spec, dir, opt.engine, names.size(), outcome, result.exits);
    return outcome;
}

}  // namespace troupe::run
