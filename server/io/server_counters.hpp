// What the server ignored, clamped or did to its robots, counted by kind.
// Every counter is a named field, so a typo is a compile error; by_name()
// gives results.json its "counters" object.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace troupe {

struct ServerCounters {
    // Rejected messages (trial_status_t.rejected_messages is their sum).
    std::int64_t garbled = 0;        // does not decode as its channel's type, an unknown supervisor action, or on a lane not an LCM message
    std::int64_t foreign_trial = 0;  // names another trial
    std::int64_t unknown_robot = 0;  // names a robot not in the world, or arrived on another robot's channel
    std::int64_t stale_step = 0;     // lock-step: a command for a step other than the current one (and not a repeat)
    std::int64_t not_attached = 0;   // a command from a robot that is not attached
    std::int64_t bad_mac = 0;        // with a trial secret: an attach, command, detach or supervisor message without its MAC
    std::int64_t replayed = 0;       // with a trial secret: a signed message sent again (supervisor number not rising, replaced nonce, detach of another attachment, real-time step taken)
    // Accepted, but not as sent.
    std::int64_t clamped = 0;           // a command with NaN or out-of-range values (applied, clamped)
    std::int64_t refused_set_pose = 0;  // a SET_POSE for no such object, a puck at home, or a pose outside the arena
    std::int64_t refused_events = 0;    // a supervisor EVENT that makes no sense (unknown kind, no robot named, ...)
    std::int64_t refused_lanes = 0;     // an attach asking for a data URL that is not one of the trial's data lanes (served on the base URL)
    // What happened to the robots.
    std::int64_t attaches = 0;
    std::int64_t detaches_deadline = 0;   // lock-step: no command within the deadline
    std::int64_t watchdog_stops = 0;      // real time: latest command too old, motors stopped (the robot stays attached)
    std::int64_t detaches_requested = 0;  // the robot said it was leaving
    std::int64_t resent = 0;              // lock-step: readings published again to a robot that had not answered
    std::int64_t repeated = 0;            // lock-step: a robot's command repeated for a step it had already answered (ignored, not an error)
    std::int64_t dropped = 0;             // datagrams the kernel dropped on the command lane, its receive buffer full (a flood, or a burst)
    std::int64_t after_detach = 0;        // a command of an ended attachment, for a step whose readings it was sent (a late answer: ignored, not an error)

    std::int64_t rejected() const { return garbled + foreign_trial + unknown_robot + stale_step + not_attached + bad_mac + replayed; }

    std::map<std::string, std::int64_t> by_name() const {
        return {{"garbled", garbled},
                {"foreign_trial", foreign_trial},
                {"unknown_robot", unknown_robot},
                {"stale_step", stale_step},
                {"not_attached", not_attached},
                {"bad_mac", bad_mac},
                {"replayed", replayed},
                {"clamped", clamped},
                {"refused_set_pose", refused_set_pose},
                {"refused_events", refused_events},
                {"refused_lanes", refused_lanes},
                {"attaches", attaches},
                {"detaches_deadline", detaches_deadline},
                {"watchdog_stops", watchdog_stops},
                {"detaches_requested", detaches_requested},
                {"resent", resent},
                {"repeated", repeated},
                {"dropped", dropped},
                {"after_detach", after_detach}};
    }
};
// A field added above must be named in by_name() too.
static_assert(sizeof(ServerCounters) == 19 * sizeof(std::int64_t), "name every counter in by_name()");

}  // namespace troupe
