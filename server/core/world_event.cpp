#include "world_event.hpp"

namespace troupe {

std::string_view name_of(EventKind kind) {
    switch (kind) {
        case EventKind::RobotFail: return "robot_fail";
        case EventKind::RobotRecover: return "robot_recover";
        case EventKind::RobotJoin: return "robot_join";
        case EventKind::PuckMove: return "puck_move";
        case EventKind::PuckAdd: return "puck_add";
        case EventKind::PuckRemove: return "puck_remove";
    }
    return "robot_fail";
}

std::optional<EventKind> event_kind_from_name(std::string_view name) {
    for (EventKind k : kEventKinds)
        if (name_of(k) == name) return k;
    return std::nullopt;
}

std::string_view name_of(FailMode mode) { return mode == FailMode::Kill ? "kill" : "stop"; }

}  // namespace troupe
