// Supervisor commands as robot_admission vets robot messages: decode, MAC,
// trial, replay number, then the action; a refused one changes nothing.
#include "supervisor_service.hpp"

#include "lcm_codec.hpp"

#include <algorithm>

namespace troupe {

void SupervisorService::on_supervisor(const lcm::ReceiveBuffer* rbuf, const std::string& chan) {
    net_.record_received(rbuf, chan);
    ServerCounters& counters = s_.counters;
    troupe_lcm::supervisor_cmd_t cmd{};
    if (!decode_message(rbuf, cmd)) { ++counters.garbled; return; }
    using S = troupe_lcm::supervisor_cmd_t;
    // Asking for the geometry changes nothing: a viewer may ask before it knows the trial id.
    if (cmd.action == S::SEND_GEOMETRY && cmd.trial_id == 0) { feed_.publish_geometry(s_.trial); return; }
    if (!s_.opt.secret.verify(cmd)) { ++counters.bad_mac; return; }
    if (cmd.trial_id != s_.trial_id) { ++counters.foreign_trial; return; }
    if (!s_.opt.secret.empty()) {
        // Each sender numbers its messages upwards: one heard before (a replay) is refused.
        auto [it, fresh] = sequence_.try_emplace(cmd.sender, cmd.sequence);
        if (!fresh && cmd.sequence <= it->second) { ++counters.replayed; return; }
        it->second = cmd.sequence;
    }
    switch (cmd.action) {
        case S::PAUSE: s_.paused = true; s_.step_budget = 0; break;
        case S::RESUME: s_.paused = false; break;
        case S::STEP: s_.step_budget += std::max(0, cmd.steps); break;
        case S::END_TRIAL: s_.trial.end(TrialEnd::Supervisor); break;
        case S::SET_POSE: set_pose(cmd); break;
        case S::SEND_GEOMETRY: feed_.publish_geometry(s_.trial); return;
        case S::EVENT: schedule_event(cmd.event); break;
        default: ++counters.garbled; return;
    }
    feed_.publish_status(s_.trial);
}

void SupervisorService::schedule_event(const troupe_lcm::world_event_t& wire) {
    WorldEvent e;
    std::string why;
    if (!decode_event(wire, e, why)) {
        ++s_.counters.refused_events;
        s_.log("supervisor EVENT refused: " + why);
        return;
    }
    s_.trial.schedule(std::move(e));
}

void SupervisorService::set_pose(const troupe_lcm::supervisor_cmd_t& cmd) {
    const Pose2 pose{cmd.x_m, cmd.y_m, cmd.yaw_rad};
    const std::optional<int> puck = puck_of_object_name(cmd.object);
    const bool ok = puck ? s_.trial.move_puck(*puck, pose) : s_.trial.move_robot(s_.sim.robot_index(cmd.object), pose);
    if (!ok) {
        ++s_.counters.refused_set_pose;
        s_.log("supervisor SET_POSE refused for '" + cmd.object + "' (no such object, home, or outside the arena)");
    }
}

}  // namespace troupe
