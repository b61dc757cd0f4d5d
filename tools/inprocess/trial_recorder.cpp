#include "trial_recorder.hpp"

#include "state_message.hpp"

#include <troupe_lcm/robot_state_t.hpp>
#include <troupe_lcm/trial_status_t.hpp>


namespace troupe {

namespace {
// As the server does (server/io/arena_server.cpp): geometry now and then, status every 50 steps.
constexpr std::int64_t kGeometryEverySteps = 1000;
constexpr std::int64_t kStatusEverySteps = 50;
}  // namespace

TrialRecorder::TrialRecorder(const std::string& path, std::string channel_prefix, std::int64_t trial_id)
    : log_(path), prefix_(std::move(channel_prefix)), trial_id_(trial_id) {}

void TrialRecorder::write_world(const Trial& trial) {
    troupe_lcm::world_snapshot_t snap{};
    snap.header = {trial_id_, trial.step_index(), ""};
    attached_.assign(static_cast<std::size_t>(trial.sim().robot_count()), 1);
    snapshots_.encode(trial, attached_, snap);
    write(prefix_ + "/WORLD", snap, trial.sim().sim_time_s());
    last_world_step_ = trial.step_index();
}

void TrialRecorder::pre_step(Trial& trial) {
    const std::int64_t k = trial.step_index();
    const double t = trial.sim().sim_time_s();
    if (k % kGeometryEverySteps == 0) {
        troupe_lcm::world_geometry_t g{};
        encode_geometry(trial.world(), g);
        g.header = {trial_id_, k, ""};
        write(prefix_ + "/GEOMETRY", g, t);
    }
    if (k % kStatusEverySteps == 0) {
        troupe_lcm::trial_status_t s{};
        encode_status(trial, troupe_lcm::trial_status_t::RUNNING, trial.sim().robot_count(), "", s);
        s.header.trial_id = trial_id_;
        write(prefix_ + "/STATUS", s, t);
    }
    write_world(trial);
}

void TrialRecorder::finished(Trial& trial) {
    if (last_world_step_ != trial.step_index()) write_world(trial);
    troupe_lcm::trial_status_t s{};
    encode_status(trial, troupe_lcm::trial_status_t::FINISHED, trial.sim().robot_count(), std::string(name_of(trial.end_reason())), s);
    s.header.trial_id = trial_id_;
    write(prefix_ + "/STATUS", s, trial.sim().sim_time_s());
}

void TrialRecorder::robot_step(const Trial& trial, int robot, const troupe_lcm::robot_data_t& data,
                               const troupe_lcm::robot_cmd_t& cmd, const client::Controller& controller) {
    const std::string base = prefix_ + "/" + trial.world().robots[static_cast<std::size_t>(robot)].name;
    const double t = trial.sim().sim_time_s();
    write(base + "/DATA", data, t);
    write(base + "/CMD", cmd, t);
    troupe_lcm::robot_state_t state{};
    client::encode_state(controller, data.header, state);
    write(base + "/STATE", state, t);
}

}  // namespace troupe
