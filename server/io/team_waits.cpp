// The waits of team_waits.hpp; each gives up after --start-wait-ms and says
// why in the log, never silently.
#include "team_waits.hpp"

#include <string>

namespace troupe {

void TeamWaits::wait_for_robots(const std::atomic<bool>& stop) {
    // With none attached the trial does not start (keep_team ends it and says so).
    const int team = s_.sim.robot_count();
    if (!wait_until(stop, [&] { return s_.links.attached_count() >= team; }) && s_.links.attached_count() > 0)
        s_.log("starting with " + std::to_string(s_.links.attached_count()) + " of " + std::to_string(team) +
               " robots attached; the rest may attach late");
}

void TeamWaits::wait_for_robot(int i, const std::atomic<bool>& stop) {
    if (!wait_until(stop, [&] { return s_.links[i].attached; }))
        s_.log("robot " + s_.robot_name(i) + " did not attach within " + std::to_string(s_.opt.start_wait_ms) +
               " ms; going on without it (it may attach late)");
}

// Stepping without robots would simulate an empty world, in lock-step at full speed to the
// time limit. A robot killed by an event is the trial's own design (it may be started again).
bool TeamWaits::team_gone() const {
    if (s_.links.attached_count() > 0) return false;
    for (int i = 0; i < static_cast<int>(s_.links.size()); ++i)
        if (!s_.links[i].killed) return true;
    return false;
}

bool TeamWaits::keep_team(const std::atomic<bool>& stop, bool wait) {
    if (!team_gone()) return true;
    if (wait) {
        s_.log("no robot attached at step " + std::to_string(s_.sim.step_index()) + "; waiting up to " +
               std::to_string(s_.opt.start_wait_ms) + " ms for one to attach");
        if (wait_until(stop, [&] { return s_.links.attached_count() > 0; })) return true;
    }
    if (stop || s_.trial.finished()) return false;
    s_.log("no robot attached at step " + std::to_string(s_.sim.step_index()) + ": the trial ends");
    s_.trial.end(TrialEnd::NoRobots);
    return false;
}

bool TeamWaits::wait_while_paused(const std::atomic<bool>& stop) {
    using Clock = ServerState::Clock;
    auto next_status = Clock::now();
    while (s_.paused && s_.step_budget == 0 && !stop && !s_.trial.finished()) {
        if (Clock::now() >= next_status) {
            feed_.publish_status(s_.trial);
            next_status = Clock::now() + std::chrono::milliseconds(500);
        }
        net_.handle(50);
    }
    return !stop && !s_.trial.finished();
}

}  // namespace troupe
