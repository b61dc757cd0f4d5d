// Maps the simulation core's readings and commands, the world's geometry and
// the trial's state to and from the LCM wire types of proto_lcm. No sockets;
// the only state is the snapshot encoder's list of behaviour names.
#pragma once

#include "readings.hpp"
#include "trial.hpp"

#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/robot_data_t.hpp>
#include <troupe_lcm/trial_status_t.hpp>
#include <troupe_lcm/world_event_t.hpp>
#include <troupe_lcm/world_geometry_t.hpp>
#include <troupe_lcm/world_snapshot_t.hpp>

#include <cstdint>
#include <string>
#include <string_view>

namespace troupe {

void encode_readings(const RobotReadings& in, troupe_lcm::robot_data_t& out);

// Converts without validation; Simulation::set_command clamps what is out of range.
RobotCommand decode_command(const troupe_lcm::robot_cmd_t& in);
// A command's behaviour name as the trial's record keeps it: a robot may send anything, but the
// record holds short plain names (at most 32 of letters, digits, '_', '-'), else "(unnamed)".
std::string_view behaviour_name(const std::string& name);

void encode_geometry(const WorldDef& world, troupe_lcm::world_geometry_t& out);
// Its obstacles, object kinds, objects' kinds and extra homes (the message's last block; encode_geometry calls it).
void encode_obstacles_and_objects(const WorldDef& world, troupe_lcm::world_geometry_t& out);

// An applied world event as <prefix>/EVENT announces it.
void encode_event(const AppliedEvent& applied, std::int64_t trial_id, troupe_lcm::world_event_t& out);
// A supervisor's world event; false (and why) for one that makes no sense.
bool decode_event(const troupe_lcm::world_event_t& in, WorldEvent& out, std::string& why);

// The trial's clock, Util and counts (header.trial_id and the message counters are the caller's).
void encode_status(const Trial& trial, std::int8_t state, int robots_attached, const std::string& end_reason,
                   troupe_lcm::trial_status_t& out);

// Snapshots name each robot's reported behaviour by an index into a list of
// the names seen so far; the encoder keeps that list for the trial.
class SnapshotEncoder {
public:
    // attached: per robot, whether it is attached (1) or not (0).
    void encode(const Trial& trial, const std::vector<std::uint8_t>& attached, troupe_lcm::world_snapshot_t& out);

private:
    int behaviour_index(const std::string& name);
    std::vector<std::string> names_;
};

}  // namespace troupe
