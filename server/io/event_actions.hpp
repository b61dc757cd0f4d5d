// What the server does about the world events applied at the start of a step:
// each is announced on P/EVENT (applied or not), and what touches a robot's
// process is done to its link. The process itself is its launcher's
// (troupe-run starts and kills it when it hears the event): a killed robot is
// detached and told so; one that joins, or recovers from a kill, is waited for
// in lock-step, so that it takes part from the step it entered at.
#pragma once

#include "robot_admission.hpp"
#include "server_state.hpp"
#include "server_transport.hpp"
#include "team_waits.hpp"

#include <atomic>

namespace troupe {

class EventActions {
public:
    EventActions(ServerState& state, ServerTransport& transport, RobotAdmission& admission, TeamWaits& waits)
        : s_(state), net_(transport), admission_(admission), waits_(waits) {}

    // The events of the trial's current step; call once per step, before its readings go out.
    void act(const std::atomic<bool>& stop);

private:
    ServerState& s_;
    ServerTransport& net_;
    RobotAdmission& admission_;
    TeamWaits& waits_;
};

}  // namespace troupe
