// libFuzzer: every message troupe-server accepts, as bytes off the wire, decoded
// and then handled as the server handles it (a command applied and stepped, a
// supervisor event scheduled and applied, a pose set), and a whole datagram as
// the server's lane socket reads it, a bundle of commands each applied as a
// command alone is. The first byte picks the channel's type.
// Nothing here may crash, hang or trip a sanitizer.
#include "lane_receiver.hpp"
#include "lcm_codec.hpp"
#include "lcm_lanes.hpp"
#include "message_auth.hpp"
#include "receive.hpp"
#include "trial.hpp"

#include <troupe_lcm/attach_request_t.hpp>
#include <troupe_lcm/commands_bundle_t.hpp>
#include <troupe_lcm/detach_t.hpp>
#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/robot_state_t.hpp>
#include <troupe_lcm/supervisor_cmd_t.hpp>

#include <algorithm>
#include <cstddef>
#include <string>
#include <cstdint>

namespace {

troupe::WorldDef small_world() {
    troupe::WorldDef w;
    w.arena = {6.0, 6.0};
    w.home = {0.0, 1.0, 0.0, 6.0};
    w.time_limit_s = 2.0;
    w.robots = {{"robot0", {3.0, 2.0, 0.0}}, {"robot1", {3.0, 4.0, 3.14}}};
    w.pucks = {{4.0, 2.0, troupe::Colour::Red}, {4.0, 4.0, troupe::Colour::Blue}, {2.0, 3.0, troupe::Colour::Green}};
    return w;
}

void run(troupe::Trial& trial, int steps) {
    trial.start();
    for (int k = 0; k < steps && !trial.finished(); ++k) trial.step();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    static const troupe::WorldDef world = small_world();
    // Every message is checked against a secret too, as a server with --secret-file does first.
    static const troupe::TrialSecret secret = troupe::TrialSecret::from_text("a secret for fuzzing, 32 bytes..");
    const std::uint8_t* body = data + 1;
    const std::size_t n = size - 1;
    troupe::Trial trial(world, 1);
    switch (data[0] % 7) {
        case 0: {
            troupe_lcm::attach_request_t m{};
            if (!troupe::decode_message(body, n, m)) break;
            (void)secret.verify(m);
            (void)trial.sim().robot_index(m.robot);
            (void)troupe::data_lane_of("udpm://239.255.76.67:7667?ttl=0", m.data_url);  // what the server makes of a lane request
            break;
        }
        case 1: {
            troupe_lcm::robot_cmd_t m{};
            if (!troupe::decode_message(body, n, m)) break;
            (void)secret.verify(m);
            const int robot = trial.sim().robot_index(m.header.robot);
            trial.set_command(robot >= 0 ? robot : 0, troupe::decode_command(m), m.behaviour);
            run(trial, 5);
            break;
        }
        case 2: {
            troupe_lcm::detach_t m{};
            if (troupe::decode_message(body, n, m)) (void)trial.sim().robot_index(m.header.robot), (void)secret.verify(m);
            break;
        }
        case 3: {
            troupe_lcm::supervisor_cmd_t m{};
            if (!troupe::decode_message(body, n, m)) break;
            (void)secret.verify(m);
            if (m.action == troupe_lcm::supervisor_cmd_t::EVENT) {
                troupe::WorldEvent e;
                std::string why;
                if (troupe::decode_event(m.event, e, why)) {
                    e.step = e.step < 0 ? 0 : e.step % 20;  // within the trial
                    trial.schedule(e);
                }
            } else if (m.action == troupe_lcm::supervisor_cmd_t::SET_POSE) {
                trial.sim().set_robot_pose(trial.sim().robot_index(m.object), {m.x_m, m.y_m, m.yaw_rad});
                trial.sim().set_puck_pose(static_cast<int>(m.steps % 4) - 1, {m.x_m, m.y_m, m.yaw_rad});
            }
            run(trial, 25);
            break;
        }
        case 4: {
            troupe_lcm::robot_state_t m{};
            (void)troupe::decode_message(body, n, m);
            break;
        }
        case 5: {
            // A datagram on the command lane: taken apart as LCM's wire format, then a command as in case 1.
            troupe::LaneReceiver lane("memq://");
            lane.subscribe("TROUPE/[^/]+/CMD", [&](const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
                troupe_lcm::robot_cmd_t m{};
                if (!troupe::decode_message(rbuf, m) || channel != "TROUPE/" + m.header.robot + "/CMD") return;
                trial.set_command(std::max(0, trial.sim().robot_index(m.header.robot)), troupe::decode_command(m), m.behaviour);
                run(trial, 5);
            });
            (void)lane.dispatch(body, n, 0);
            break;
        }
        case 6: {
            // As server/io/robot_admission.cpp takes a bundle: each command vetted and applied as though it came alone.
            troupe_lcm::commands_bundle_t m{};
            if (!troupe::decode_message(body, n, m)) break;
            const auto count = static_cast<std::size_t>(m.commands_count);
            for (std::size_t k = 0; k < count && k < m.commands.size(); ++k) {
                const troupe_lcm::robot_cmd_t& cmd = m.commands[k];
                (void)secret.verify(cmd);
                trial.set_command(std::max(0, trial.sim().robot_index(cmd.header.robot)), troupe::decode_command(cmd), cmd.behaviour);
            }
            run(trial, 5);
            break;
        }
    }
    return 0;
}
