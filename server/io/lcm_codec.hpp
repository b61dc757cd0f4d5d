// Maps the simulation core's readings and commands to and from the LCM wire
// types of proto_lcm. Pure functions: no sockets, no state.
#pragma once

#include "readings.hpp"
#include "simulation.hpp"

#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/robot_data_t.hpp>
#include <troupe_lcm/world_snapshot_t.hpp>

#include <cstdint>
#include <string>

namespace troupe {

void encode_readings(const RobotReadings& in, troupe_lcm::robot_data_t& out);

// Converts without validation; Simulation::set_command clamps what is out of range.
RobotCommand decode_command(const troupe_lcm::robot_cmd_t& in);

void encode_snapshot(const Simulation& sim, const std::vector<std::uint8_t>& attached, troupe_lcm::world_snapshot_t& out);

}  // namespace troupe
