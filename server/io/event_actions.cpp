// One pass over the events applied at the current step, in the order the
// trial applied them (the order troupe-run hears them in).
#include "event_actions.hpp"

#include "lcm_codec.hpp"

#include <troupe_lcm/world_event_t.hpp>

#include <string>

namespace troupe {

void EventActions::act(const std::atomic<bool>& stop) {
    for (const AppliedEvent& a : s_.trial.events_applied_now()) {
        troupe_lcm::world_event_t msg{};
        encode_event(a, s_.trial_id, msg);
        net_.publish_for_observers(s_.channels.event(), msg);
        s_.log(std::string(name_of(a.event.kind)) + " at step " + std::to_string(a.step) + ": " + a.outcome);
        if (!a.applied) continue;
        RobotLinks& links = s_.links;
        if (a.event.kind == EventKind::RobotJoin) {
            while (static_cast<int>(links.size()) < s_.sim.robot_count()) links.add(s_.robot_name(static_cast<int>(links.size())));
            net_.team_grew(links.size());
            if (s_.opt.mode == ClockMode::LockStep) waits_.wait_for_robot(a.robot, stop);
        } else if (a.event.kind == EventKind::RobotFail && a.event.mode == FailMode::Kill) {
            links[a.robot].killed = true;
            if (links[a.robot].attached) admission_.detach(a.robot, "robot_fail (kill) at step " + std::to_string(a.step), true);
        } else if (a.event.kind == EventKind::RobotRecover && a.event.mode == FailMode::Kill) {
            links[a.robot].killed = false;
            if (s_.opt.mode == ClockMode::LockStep) waits_.wait_for_robot(a.robot, stop);
        }
    }
}

}  // namespace troupe
