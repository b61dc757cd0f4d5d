// Who may take part, and which commands count: the server's handlers of
// P/ATTACH, P/NAME/CMD and P/DETACH. Each message is vetted in one order
// (decodes, MAC with a trial secret, this trial, a robot of the world on its
// own channel, attached, the nonce of its attachment, the step) and what fails
// is counted (server_counters.hpp) and, for a command, noted on the robot's
// link so that a robot detached at its deadline is told why its commands did
// not count. The link state itself is robot_links'; docs/PROTOCOL.md the contract.
#pragma once

#include "server_state.hpp"
#include "server_transport.hpp"

#include <lcm/lcm-cpp.hpp>

#include <string>

namespace troupe {

class RobotAdmission {
public:
    RobotAdmission(ServerState& state, ServerTransport& transport) : s_(state), net_(transport) {}

    void on_attach(const lcm::ReceiveBuffer* rbuf, const std::string& chan);
    void on_command(const lcm::ReceiveBuffer* rbuf, const std::string& chan);
    void on_detach(const lcm::ReceiveBuffer* rbuf, const std::string& chan);

    // Ends robot i's attachment (its motors stop, the trial's record says why); tell_robot: a P/DETACH from the server says so.
    void detach(int i, const std::string& reason, bool tell_robot);

private:
    ServerState& s_;
    ServerTransport& net_;
};

}  // namespace troupe
