// troupe-robot: runs the behaviour-based controller of one or more robots,
// each seeing only its own devices over LCM.
#include "cli_parse.hpp"
#include "channel_prefix.hpp"
#include "channels.hpp"
#include "control/controller.hpp"
#include "control/param_keys.hpp"
#include "control/state_message.hpp"
#include "bundle_reader.hpp"
#include "robot_link.hpp"

#include "exit_status.hpp"
#include "lcm_lanes.hpp"
#include "main_guard.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <sstream>

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using namespace troupe::client;

struct Robot {
    std::string name;
    std::unique_ptr<RobotLink> link;
    std::unique_ptr<Controller> controller;  // made on attach: the home region comes with the reply
    std::string state_channel;
    std::chrono::steady_clock::time_point attach_started;
    bool done = false;
};

void publish_state(Robot& r, const troupe_lcm::robot_data_t& data) {
    troupe_lcm::robot_state_t s{};
    encode_state(*r.controller, data.header, s);
    r.link->state_lcm().publish(r.state_channel, &s);
}

}  // namespace

// main's body; main below runs it inside run_main (common/main_guard.hpp).
static int program_main(int argc, char** argv) {
    CLI::App app{"troupe-robot: behaviour-based foraging controllers (troupe-robot --algorithms lists them).\n"
                 "Each robot attaches to a troupe-server, reads its own devices every step and answers with a command."};
    std::string robot, robots_csv, algorithm, params_path, url, prefix = std::string(troupe::kDefaultChannelPrefix);
    std::uint64_t seed = 1;
    bool wait = false, no_state = false;
    int attach_timeout_ms = 10000, silence_ms = 2000;
    auto* one = app.add_option("--robot", robot, "Robot name (from the world file)");
    auto* many = app.add_option("--robots", robots_csv, "Several robots in this process, comma-separated (independent state and streams)");
    one->excludes(many);
    app.add_option("--algorithm", algorithm, algorithm_names_text() + " (required)")
        ->check(CLI::Validator(
            [](std::string& v) {
                return troupe::client::find_algorithm(v) ? std::string()
                                                         : "unknown algorithm '" + v + "' (expected " + troupe::client::algorithm_names_text() + ")";
            },
            "ALGORITHM"));
    app.add_option("--params", params_path, "Controller parameter file (YAML, docs/CONTROLLERS.md); defaults otherwise")
        ->check(CLI::ExistingFile);
    app.add_option("--seed", seed, "Trial seed; each robot's stream derives from it and the robot's name")->capture_default_str();
    app.add_option("--lcm-url", url, "LCM URL (default: LCM's own)");
    app.add_option("--channel-prefix", prefix, "Channel prefix")->capture_default_str();
    int data_lane = -1;
    std::string data_url;
    auto* lane_opt = app.add_option("--data-lane", data_lane,
                                    "Hear this process's DATA on data lane K of the LCM URL (port + 3 + K; docs/PROTOCOL.md, \"Lanes\")")
                         ->check(CLI::Range(0, troupe::kMaxDataLanes - 1));
    app.add_option("--data-url", data_url, "Hear this process's DATA on this data lane URL")->excludes(lane_opt);
    app.add_option("--attach-timeout-ms", attach_timeout_ms, "Give up when no server answers the attach within this")
        ->capture_default_str();
    app.add_option("--silence-ms", silence_ms, "Stop and leave when the server is silent this long")->capture_default_str();
    int resend_ms = 100;
    double resend_min_ms = 20.0;
    app.add_option("--resend-ms", resend_ms,
                   "Lock-step: the longest wait for the next step before the command goes again (lost datagrams), and the wait "
                   "before the server's pace has been measured; in between, the wait adapts to it")
        ->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--resend-min-ms", resend_min_ms, "Lock-step: the shortest wait for the next step before the command goes again")
        ->capture_default_str()->check(CLI::Range(0.01, 60000.0));
    bool bundle = false;
    app.add_flag("--bundle", bundle,
                 "Ask for the readings of this process's robots bundled, a few datagrams a step for all of them, and send their "
                 "commands bundled likewise (needs --data-lane or --data-url and a server that knows bundles; "
                 "docs/PROTOCOL.md, \"Bundled readings\")");
    bool commands_on_data_lane = false;
    app.add_flag("--commands-on-data-lane", commands_on_data_lane,
                 "Send the robots' commands on their data lane, which the server then hears too, not on the shared command lane: "
                 "for an LCM binding that joins the group of every URL it publishes on (needs --data-lane or --data-url; "
                 "not with --bundle; docs/PROTOCOL.md, \"Commands on the data lane\")");
    app.add_flag("--wait", wait, "Keep waiting for a server and re-attach when it goes silent or restarts");
    app.add_flag("--no-state", no_state,
                 "Do not publish <prefix>/<robot>/STATE (on lanes it goes out only when the server says someone hears it)");
    std::string secret_file;
    app.add_option("--secret-file", secret_file,
                   "Sign attach requests, commands and detaches with this trial secret, and take only server messages signed with it "
                   "(docs/PROTOCOL.md, \"Authentication\")");
    bool print_keys = false;
    app.add_flag("--param-keys", print_keys, "Print the table of the parameter file's numeric keys (docs/CONTROLLERS.md) and exit");
    bool print_algorithms = false;
    app.add_flag("--algorithms", print_algorithms, "List the algorithms with their keys (defaults, ranges) and reported values, and exit");
    bool print_params = false;
    app.add_flag("--print-params", print_params, "Print every numeric parameter as read (--params over the defaults) and exit");
    TROUPE_CLI_PARSE(app, argc, argv)
    if (resend_min_ms > resend_ms) {
        std::fprintf(stderr, "troupe-robot: --resend-min-ms (%g) is more than --resend-ms (%d)\n", resend_min_ms, resend_ms);
        return troupe::kExitUsage;
    }
    if (const std::string why = troupe::channel_prefix_error(prefix); !why.empty()) {
        std::fprintf(stderr, "troupe-robot: --channel-prefix: %s\n", why.c_str());
        return troupe::kExitUsage;
    }
    if (print_algorithms) {
        std::fputs(algorithms_text().c_str(), stdout);
        return troupe::kExitOk;
    }
    if (print_keys) {
        std::fputs(param_keys_markdown().c_str(), stdout);
        return troupe::kExitOk;
    }
    ControllerParams params;
    if (!params_path.empty()) {
        try {
            params = load_params_file(params_path);
        } catch (const ParamsFileError& e) {
            std::fprintf(stderr, "troupe-robot: %s\n", e.what());
            return troupe::kExitUsage;
        }
    }
    if (print_params) {
        // Every numeric key as the controllers will use it: the file's values over the defaults.
        for (const ParamKey& k : param_keys())
            std::printf("%s: %s\n", std::string(k.path).c_str(), troupe::number_text_exact(k.get(params)).c_str());
        return troupe::kExitOk;
    }

    if (algorithm.empty()) {
        std::fprintf(stderr, "troupe-robot: --algorithm is required (see --help)\n");
        return troupe::kExitUsage;
    }
    std::vector<std::string> names;
    if (!robot.empty()) names.push_back(robot);
    std::stringstream csv(robots_csv);
    for (std::string n; std::getline(csv, n, ',');)
        if (!n.empty()) names.push_back(n);
    if (names.empty()) {
        std::fprintf(stderr, "troupe-robot: give --robot NAME or --robots A,B,...\n");
        return troupe::kExitUsage;
    }
    for (const std::string& n : names)
        if (const std::string why = troupe::robot_name_error(prefix, n); !why.empty()) {
            std::fprintf(stderr, "troupe-robot: %s: %s\n", robot.empty() ? "--robots" : "--robot", why.c_str());
            return troupe::kExitUsage;
        }

    troupe::TrialSecret secret;
    if (!secret_file.empty()) {
        try {
            secret = troupe::TrialSecret::from_file(secret_file);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "troupe-robot: --secret-file: %s\n", e.what());
            return troupe::kExitUsage;
        }
    }

    lcm::LCM lcm(troupe::url_to_listen_on(url));
    if (!lcm_ok(lcm, url, "troupe-robot")) return troupe::kExitFailure;
    if (data_lane >= 0) data_url = troupe::data_lane_url(url, data_lane);
    if (data_lane >= 0 && data_url.empty()) {
        std::fprintf(stderr, "troupe-robot: --data-lane needs a udpm:// LCM URL with room for the lane's port\n");
        return troupe::kExitUsage;
    }
    if (bundle && data_url.empty()) {
        std::fprintf(stderr, "troupe-robot: --bundle needs a data lane (--data-lane K or --data-url URL): bundles travel on data lanes only\n");
        return troupe::kExitUsage;
    }
    if (commands_on_data_lane && (data_url.empty() || bundle)) {
        std::fprintf(stderr, "troupe-robot: --commands-on-data-lane needs a data lane (--data-lane K or --data-url URL) and no --bundle\n");
        return troupe::kExitUsage;
    }
    ClientLanes lanes(lcm, url, data_url, commands_on_data_lane);
    if (std::string why; !lanes.good(why)) {
        std::fprintf(stderr, "troupe-robot: %s\n", why.c_str());
        return troupe::kExitUsage;
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);

    BundleReader bundles(lanes, prefix, secret);
    CommandBundle commands(prefix);
    std::vector<Robot> robots;
    for (const std::string& n : names) {
        Robot r;
        r.name = n;
        LinkOptions link_options{prefix, n, silence_ms, secret, attach_timeout_ms, bundle};
        link_options.resend_ms = resend_ms;
        link_options.resend_min_us = static_cast<int>(std::lround(resend_min_ms * 1000.0));
        r.link = std::make_unique<RobotLink>(lanes, std::move(link_options));
        if (bundle) {
            bundles.add(*r.link);
            r.link->bundle_commands(commands);
        }
        r.state_channel = troupe::Channels(prefix).state(n);
        r.attach_started = std::chrono::steady_clock::now();
        r.link->start_attach();
        robots.push_back(std::move(r));
    }

    int exit_code = 0;
    std::size_t done = 0;
    while (!g_stop && done < robots.size()) {
        // What has come, up to a step's DATA for each robot of the process, then decide; awake
        // again at the latest when a command is due to go again.
        auto wake = std::chrono::microseconds(20000);
        for (const Robot& r : robots)
            if (!r.done) wake = std::min(wake, r.link->wake_in());
        int heard = lanes.handle(wake);
        while (heard > 0 && heard < static_cast<int>(robots.size())) {
            const int more = lanes.handle(0);
            if (more == 0) break;
            heard += more;
        }
        for (Robot& r : robots) {
            if (r.done) continue;
            r.link->tick();
            const auto state = r.link->state();
            auto finish = [&](int code, const std::string& why) {
                if (!why.empty()) std::fprintf(stderr, "troupe-robot: %s: %s\n", r.name.c_str(), why.c_str());
                r.done = true;
                ++done;
                exit_code = std::max(exit_code, code);
            };
            if (state == LinkState::Finished) { finish(0, ""); continue; }
            if (state == LinkState::Refused) { finish(troupe::kExitUsage, r.link->error()); continue; }
            const bool attach_late = state == LinkState::Attaching &&
                std::chrono::steady_clock::now() - r.attach_started > std::chrono::milliseconds(attach_timeout_ms);
            if (attach_late && !wait) { finish(troupe::kExitServerSilent, "no server answered the attach request"); continue; }
            if (state == LinkState::Detached) {
                if (!wait) { finish(troupe::kExitServerSilent, r.link->error() + "; stopping"); continue; }
                std::fprintf(stderr, "troupe-robot: %s: %s; attaching again\n", r.name.c_str(), r.link->error().c_str());
                r.controller.reset();  // a new attachment starts a fresh controller (as a rebooted robot would)
                r.attach_started = std::chrono::steady_clock::now();
                r.link->start_attach();
                continue;
            }
            if (!r.link->take_readings()) continue;
            if (!r.controller) {
                const auto& h = r.link->home();
                HomeRegion home = params.home_override ? params.home : HomeRegion{h.x_min_m, h.x_max_m, h.y_min_m, h.y_max_m};
                r.controller = std::make_unique<Controller>(r.name, make_algorithm(algorithm, params), params, home, seed);
                if (!params.home_override) {
                    std::vector<HomeRegion> extra;
                    for (const auto& e : r.link->extra_homes()) extra.push_back({e.x_min_m, e.x_max_m, e.y_min_m, e.y_max_m});
                    r.controller->set_extra_homes(std::move(extra));
                }
            }
            const Decision& d = r.controller->step(readings_from(r.link->readings()));
            r.link->send(d.command, std::string(name_of(d.behaviour)));
            // STATE is for watching: not sent where, by the server's word, nobody hears it.
            if (!no_state && r.link->state_wanted()) publish_state(r, r.link->readings());
        }
        commands.flush();  // the pass's commands, bundled (none unless --bundle)
    }
    for (Robot& r : robots) r.link->detach(g_stop ? "stopped by a signal" : "leaving");
    if (!secret.empty()) {
        // What was dropped of the server's messages (docs/PROTOCOL.md, "Signed server messages").
        const auto say = [](const std::string& who, const ServerMessageDrops& d) {
            std::fprintf(stderr, "troupe-robot: %s: server messages dropped: %lld unsigned, %lld bad MAC, %lld replayed\n", who.c_str(),
                         static_cast<long long>(d.unsigned_messages), static_cast<long long>(d.bad_mac),
                         static_cast<long long>(d.replayed));
        };
        for (const Robot& r : robots) say(r.name, r.link->drops());
        if (bundle) say("bundles", bundles.drops());
    }
    return exit_code;
}

int main(int argc, char** argv) {
    return troupe::run_main("troupe-robot", [&] { return program_main(argc, argv); });
}
