// A change to the world at a given step, as data (SPEC section 1: robots fail
// and join, pucks are moved by others). A world file and an experiment file
// list them (`events:`); the supervisor channel sends them during a trial.
// The trial applies each at the start of its step, before that step's
// readings (server/trial/world_events.hpp), so the same seed and the same
// events give the same trial, over LCM and in process.
#pragma once

#include "colour.hpp"
#include "geometry.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace troupe {

enum class EventKind : std::uint8_t {
    RobotFail,     // the robot fails (mode)
    RobotRecover,  // a failed robot works again
    RobotJoin,     // a robot the world did not start with enters it
    PuckMove,      // pucks are moved (to a pose, or each to a random free pose)
    PuckAdd,       // a puck is added
    PuckRemove,    // pucks are taken out of the task
};
inline constexpr std::array<EventKind, 6> kEventKinds{EventKind::RobotFail, EventKind::RobotRecover, EventKind::RobotJoin,
                                                      EventKind::PuckMove, EventKind::PuckAdd, EventKind::PuckRemove};
// "robot_fail", "robot_recover", "robot_join", "puck_move", "puck_add", "puck_remove".
std::string_view name_of(EventKind kind);
std::optional<EventKind> event_kind_from_name(std::string_view name);

enum class FailMode : std::uint8_t {
    Stop,  // motors off, its puck dropped where it is; it still senses and decides, its commands are ignored
    Kill,  // its process dies: the server detaches it (its gripper holds what it held)
};
std::string_view name_of(FailMode mode);  // "stop", "kill"

// Which pucks an event acts on.
enum class PuckSet : std::uint8_t { One, Colour, All };

// Where a moved, added or joining body goes.
enum class Placement : std::uint8_t {
    Pose,       // the event's pose
    Random,     // each to a uniformly random free pose in the arena, outside home
    StartLine,  // robots: the first free place on the world's start line
};

struct WorldEvent {
    std::int64_t step = 0;            // applied at the start of this step, before its readings
    EventKind kind = EventKind::RobotFail;
    std::string robot;                // robot_fail, robot_recover, robot_join: its name
    std::string model = "default";    // robot_join: the joining robot's model (WorldDef::models())
    FailMode mode = FailMode::Stop;   // robot_fail
    PuckSet pucks = PuckSet::One;     // puck_move, puck_remove
    int puck = -1;                    // PuckSet::One: the puck's index
    Colour colour = Colour::Red;      // PuckSet::Colour, and puck_add's colour
    Placement placement = Placement::Pose;
    Pose2 pose;                       // Placement::Pose: world frame (yaw for robots only)
    std::string source = "world";     // "world", "experiment" or "supervisor": where it came from
};

}  // namespace troupe
