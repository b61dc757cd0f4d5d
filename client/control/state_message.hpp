// A controller's last decision as the robot_state_t that troupe-robot
// publishes on <prefix>/<robot>/STATE (and a recording of an in-process trial
// writes): why the robot does what it does, for watching and for logs.
#pragma once

#include "controller.hpp"

#include <troupe_lcm/robot_state_t.hpp>

namespace troupe::client {

void encode_state(const Controller& controller, const troupe_lcm::header_t& header, troupe_lcm::robot_state_t& out);

}  // namespace troupe::client
