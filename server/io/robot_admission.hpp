// Who may take part, and which commands count: the server's handlers of
// P/ATTACH (and P/ATTACH_BUNDLED), P/NAME/CMD (and the P/CMD_BUNDLE of several) and P/DETACH. Each message is vetted in one order
// (decodes, MAC with a trial secret, this trial, a robot of the world on its
// own channel, attached, the nonce of its attachment, the step) and what fails
// is counted (server_counters.hpp) and, for a command, noted on the robot's
// link so that a robot detached at its deadline is told why its commands did
// not count. The link state itself is robot_links'; docs/PROTOCOL.md the contract.
#pragma once

#include "server_state.hpp"
#include "server_transport.hpp"

#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/robot_cmd_t.hpp>

#include <string>

namespace troupe {

class RobotAdmission {
public:
    RobotAdmission(ServerState& state, ServerTransport& transport) : s_(state), net_(transport) {}

    void on_attach(const lcm::ReceiveBuffer* rbuf, const std::string& chan);
    void on_command(const lcm::ReceiveBuffer* rbuf, const std::string& chan);
    // A commands_bundle_t: each command in it vetted as though it had come alone on its robot's CMD channel.
    void on_command_bundle(const lcm::ReceiveBuffer* rbuf, const std::string& chan);
    void on_detach(const lcm::ReceiveBuffer* rbuf, const std::string& chan);

    // Ends robot i's attachment (its motors stop, the trial's record says why); tell_robot: a P/DETACH from the server says so.
    void detach(int i, const std::string& reason, bool tell_robot);

private:
    // A decoded command for robot i (-1: none of the world's) heard on chan; rbuf: the datagram it
    // came in alone (null: from a bundle), for the mirror.
    void take_command(int i, const troupe_lcm::robot_cmd_t& cmd, const lcm::ReceiveBuffer* rbuf, const std::string& chan);

    ServerState& s_;
    ServerTransport& net_;
};

}  // namespace troupe
