// What troupe-view shows: the latest of each message of one trial (its
// geometry, the world snapshot, the trial status, each robot's STATE and
// DATA) and the history of Util, fed by the live LCM traffic or by a log,
// and turned into the JSON the page draws. It knows the wire types only: no
// server or controller code.
//
// Messages are kept as raw bytes where most of them are never looked at
// (DATA, STATE arrive every step for every robot; a frame needs only some),
// and decoded when a frame asks for them.
#pragma once

#include "channels.hpp"

#include <troupe_lcm/trial_status_t.hpp>
#include <troupe_lcm/world_geometry_t.hpp>
#include <troupe_lcm/world_snapshot_t.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace troupe::view {

// Robots whose DATA and STATE are kept before the geometry names the trial's own: past it, a
// message on a new robot's channel is ignored and counted (after the geometry, only its robots are kept).
inline constexpr std::size_t kMaxRobotsBeforeGeometry = 1024;

// What one page asked to see.
struct FrameOptions {
    int selected = -1;     // the robot whose readings, conditions and network row are shown; -1 none
    bool lasers = false;   // every robot's laser rays
};

class Scene {
public:
    explicit Scene(std::string channel_prefix)
        : channels_(std::move(channel_prefix)), geometry_channel_(channels_.geometry()), world_channel_(channels_.world()),
          status_channel_(channels_.status()) {}

    // Takes one message as it came off the wire (or out of a log). Returns
    // false for a channel the viewer does not use or bytes that do not decode.
    bool take(const std::string& channel, const void* data, std::size_t size, double wall_time_s);
    // Forgets everything (a new trial began, or a replay seeks).
    void clear();

    bool has_geometry() const { return geometry_.has_value(); }
    bool has_snapshot() const { return !snapshot_raw_.empty() || snapshot_.has_value(); }
    std::int64_t trial_id() const;
    std::int64_t step() const;
    const std::optional<troupe_lcm::world_geometry_t>& geometry() const { return geometry_; }
    // The latest snapshot, decoded when first asked for (snapshots may come every step; frames 30 times a second).
    const std::optional<troupe_lcm::world_snapshot_t>& snapshot() const;
    // DATA and STATE of a robot the trial has not (or past kMaxRobotsBeforeGeometry), ignored.
    std::uint64_t ignored_robot_messages() const { return ignored_robot_messages_; }
    // Robots whose DATA or STATE is kept.
    std::size_t robots_kept() const { return data_.size() + states_.size(); }
    // Simulation steps per wall second over the last second or so ("" before that).
    double steps_per_s() const { return steps_per_s_; }

    // {"type": "geometry", ...}: the arena, walls, home, radii, sensor geometry, names and colours.
    nlohmann::json geometry_json() const;
    // {"type": "frame", ...}: step, time, speed, state, Util and counts, every robot and puck.
    nlohmann::json frame_json(const FrameOptions& options, bool replay) const;
    // {"type": "util", ...}: the Util history seen so far (for a page that joins late).
    nlohmann::json util_json() const;

    // For replay: the history is known in advance, and clear() keeps it.
    void set_util_history(std::vector<std::array<double, 2>> history) {
        util_history_ = std::move(history);
        history_fixed_ = true;
    }

private:
    nlohmann::json selected_json(int robot) const;
    // Keeps the bytes of a robot's message when the robot is one of the trial's (or, before the geometry, while few are known).
    bool keep(std::map<std::string, std::vector<std::uint8_t>>& latest, const std::string& robot, const void* data, std::size_t size);
    void forget_robots_not_in_geometry();

    Channels channels_;
    std::string geometry_channel_, world_channel_, status_channel_;  // built once: take() compares every message's
    std::optional<troupe_lcm::world_geometry_t> geometry_;
    void decode_snapshot() const;
    mutable std::optional<troupe_lcm::world_snapshot_t> snapshot_;
    mutable std::vector<std::uint8_t> snapshot_raw_;  // the latest WORLD, not yet decoded
    std::optional<troupe_lcm::trial_status_t> status_;
    std::map<std::string, std::vector<std::uint8_t>> data_;    // robot name -> latest robot_data_t bytes
    std::map<std::string, std::vector<std::uint8_t>> states_;  // robot name -> latest robot_state_t bytes
    mutable std::vector<std::array<double, 2>> util_history_;  // (sim time s, Util_Final), one point per decoded snapshot
    std::set<std::string> robot_names_;  // the geometry's
    std::uint64_t ignored_robot_messages_ = 0;
    bool history_fixed_ = false;
    std::int64_t raw_trial_id_ = 0, raw_step_ = -1;  // of snapshot_raw_, read from its header without decoding the rest
    double rate_wall_s_ = -1.0;
    std::int64_t rate_step_ = 0;
    double steps_per_s_ = 0.0;
};

}  // namespace troupe::view
