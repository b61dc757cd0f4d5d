// troupe-scripted-robot: a test robot process driven by a script, not by a
// study algorithm. It attaches over LCM like any robot and answers every step.
#include "cli_parse.hpp"
#include "channel_prefix.hpp"
#include "exit_status.hpp"
#include "lcm_lanes.hpp"
#include "robot_link.hpp"
#include "scripted_pilot.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>
#include <unistd.h>

int main(int argc, char** argv) {
    CLI::App app{"troupe-scripted-robot: scripted test robot (modes idle, spin, wander, fetch)"};
    std::string url, prefix = "TROUPE", robot, mode = "idle";
    double forward = 0.0, turn = 0.0, tx = 0, ty = 0, home_x = 1.0;
    long die_at = -1;
    int slow_ms = 0, attach_timeout_ms = 10000;
    bool wait = false;
    app.add_option("--robot", robot, "Robot name")->required();
    app.add_option("--lcm-url", url, "LCM URL");
    app.add_option("--channel-prefix", prefix, "Channel prefix")->capture_default_str();
    app.add_option("--mode", mode, "idle | spin | wander | fetch")->check(CLI::IsMember({"idle", "spin", "wander", "fetch"}));
    app.add_option("--forward", forward, "spin: forward speed, m/s");
    app.add_option("--turn", turn, "spin and wander: turn rate, rad/s");
    app.add_option("--target-x", tx, "fetch: puck x, m");
    app.add_option("--target-y", ty, "fetch: puck y, m");
    app.add_option("--home-x", home_x, "fetch: home line x, m");
    app.add_option("--die-at-step", die_at, "Exit abruptly (as if crashed) on receiving this step");
    app.add_option("--slow-ms", slow_ms, "Sleep this long before answering each step");
    app.add_option("--attach-timeout-ms", attach_timeout_ms, "Give up attaching after this long");
    int data_lane = -1;
    app.add_option("--data-lane", data_lane, "Hear DATA on data lane K of the LCM URL (docs/PROTOCOL.md, \"Lanes\")");
    app.add_flag("--wait", wait, "Keep waiting and re-attaching when the server goes silent");
    std::string secret_file;
    app.add_option("--secret-file", secret_file, "Sign what it sends with this trial secret");
    TROUPE_CLI_PARSE(app, argc, argv)
    if (const std::string why = troupe::channel_prefix_error(prefix); !why.empty()) {
        std::fprintf(stderr, "troupe-scripted-robot: --channel-prefix: %s\n", why.c_str());
        return troupe::kExitUsage;
    }
    const troupe::TrialSecret secret = secret_file.empty() ? troupe::TrialSecret{} : troupe::TrialSecret::from_file(secret_file);

    lcm::LCM lcm(url);
    if (!troupe::client::lcm_ok(lcm, url, "troupe-scripted-robot")) return 1;
    troupe::client::ClientLanes lanes(lcm, url, data_lane >= 0 ? troupe::data_lane_url(url, data_lane) : "");
    if (std::string why; !lanes.good(why)) {
        std::fprintf(stderr, "troupe-scripted-robot: %s\n", why.c_str());
        return 2;
    }
    troupe::client::RobotLink link(lanes, {prefix, robot, 2000, secret, attach_timeout_ms});
    std::optional<troupe::test::FetchPilot> fetch;
    if (mode == "fetch") fetch.emplace(tx, ty, home_x);

    auto attach_started = std::chrono::steady_clock::now();
    link.start_attach();
    while (true) {
        lanes.handle(50);
        link.tick();
        using S = troupe::client::LinkState;
        if (link.state() == S::Finished) return 0;
        if (link.state() == S::Refused) {
            std::fprintf(stderr, "troupe-scripted-robot: %s: %s\n", robot.c_str(), link.error().c_str());
            return 2;
        }
        if (link.state() == S::Attaching && !wait &&
            std::chrono::steady_clock::now() - attach_started > std::chrono::milliseconds(attach_timeout_ms)) {
            std::fprintf(stderr, "troupe-scripted-robot: %s: no answer to attach\n", robot.c_str());
            return 4;
        }
        if (link.state() == S::Detached) {
            std::fprintf(stderr, "troupe-scripted-robot: %s: %s\n", robot.c_str(), link.error().c_str());
            if (!wait) return 4;
            attach_started = std::chrono::steady_clock::now();
            link.start_attach();
            continue;
        }
        while (link.take_readings()) {
            const auto& d = link.readings();
            if (die_at >= 0 && d.header.step >= die_at) _exit(9);
            if (slow_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(slow_ms));
            troupe::test::PilotInput in{d.gps.x_m, d.gps.y_m, d.gps.heading_rad, (d.gripper.beams & 1) != 0,
                                        d.gripper.paddles, d.gripper.lift, d.laser.ranges_m};
            troupe::test::PilotOutput out;
            if (mode == "spin") out = {forward, turn, 0};
            else if (mode == "wander") out = troupe::test::wander(in, turn);
            else if (fetch) out = fetch->decide(in);
            // The pilot speaks gripper_cmd_t's numbers (NONE, OPEN, CLOSE, LIFT, LOWER, STOP).
            using G = troupe::client::GripperCommand;
            constexpr G kByWire[] = {G::None, G::Open, G::Close, G::Lift, G::Lower, G::Stop};
            link.send({out.forward_mps, out.turn_radps, kByWire[out.gripper]}, "scripted_" + mode);
            lanes.handle(0);
        }
    }
}
