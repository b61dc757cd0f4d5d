#include "inprocess_trial.hpp"

#include "lcm_codec.hpp"
#include "robot_link.hpp"

#include <stdexcept>

namespace troupe {

InProcessTrial::InProcessTrial(const WorldDef& world, const std::string& algorithm, std::uint64_t seed,
                               const client::ControllerParams& params, TrialOptions options)
    : trial_(world, seed, std::move(options)), algorithm_(algorithm), params_(params), seed_(seed) {
    for (const RobotDef& r : world.robots) controllers_.push_back(algorithm_.empty() ? nullptr : make_controller(r.name));
    driven_.assign(world.robots.size(), algorithm_.empty() ? 1 : 0);
    killed_.assign(world.robots.size(), 0);
    restarts_.assign(world.robots.size(), 0);
}

bool InProcessTrial::running(int robot) const {
    return robot >= 0 && static_cast<std::size_t>(robot) < killed_.size() && killed_[static_cast<std::size_t>(robot)] == 0;
}

int InProcessTrial::restarts(int robot) const {
    return robot >= 0 && static_cast<std::size_t>(robot) < restarts_.size() ? restarts_[static_cast<std::size_t>(robot)] : 0;
}

void InProcessTrial::drive(int robot) {
    if (robot < 0 || robot >= trial_.sim().robot_count()) throw std::out_of_range("no robot " + std::to_string(robot));
    driven_[static_cast<std::size_t>(robot)] = 1;
    controllers_[static_cast<std::size_t>(robot)].reset();
}

bool InProcessTrial::driven(int robot) const {
    return robot >= 0 && static_cast<std::size_t>(robot) < driven_.size() && driven_[static_cast<std::size_t>(robot)] != 0;
}

const troupe_lcm::robot_data_t& InProcessTrial::wire_readings(int robot) {
    const Simulation& sim = trial_.sim();
    if (robot < 0 || robot >= sim.robot_count()) throw std::out_of_range("no robot " + std::to_string(robot));
    trial_.start();  // the readings of step 0 are final once its pre_step hooks have run
    act_on_events();
    const auto i = static_cast<std::size_t>(robot);
    if (wire_.size() < driven_.size()) {
        wire_.resize(driven_.size());
        wire_step_.resize(driven_.size(), -1);
    }
    if (wire_step_[i] != sim.step_index()) {
        troupe_lcm::robot_data_t& d = wire_[i];
        d.header = {recorder_ ? recorder_->trial_id() : 0, sim.step_index(), trial_.world().robots[i].name};
        d.sim_time_s = sim.sim_time_s();
        encode_readings(sim.readings(robot), d);
        wire_step_[i] = sim.step_index();
    }
    return wire_[i];
}

bool InProcessTrial::set_wire_command(int robot, const troupe_lcm::robot_cmd_t& command) {
    if (!driven(robot)) throw std::invalid_argument("robot " + std::to_string(robot) + " is not driven by the caller");
    trial_.start();
    act_on_events();
    return trial_.set_command(robot, decode_command(command), behaviour_name(command.behaviour));  // as the server records it
}

std::unique_ptr<client::Controller> InProcessTrial::make_controller(const std::string& robot) const {
    // As troupe-robot does: the home region from the server (the attach reply), unless the parameter file gives one.
    const WorldDef& w = trial_.world();
    const client::HomeRegion home = params_.home_override
                                        ? params_.home
                                        : client::HomeRegion{w.home.x_min_m, w.home.x_max_m, w.home.y_min_m, w.home.y_max_m};
    auto controller = std::make_unique<client::Controller>(robot, client::make_algorithm(algorithm_, params_), params_, home, seed_);
    if (!params_.home_override) {
        std::vector<client::HomeRegion> extra;
        for (const RectDef& h : w.homes) extra.push_back({h.x_min_m, h.x_max_m, h.y_min_m, h.y_max_m});
        controller->set_extra_homes(std::move(extra));
    }
    return controller;
}

// What troupe-run does to robot processes when the server announces an event:
// a killed robot has no controller; one that joins, or recovers from a kill,
// gets a fresh one (a new process), from the step it entered at.
void InProcessTrial::act_on_events() {
    if (acted_step_ == trial_.step_index()) return;
    acted_step_ = trial_.step_index();
    for (const AppliedEvent& a : trial_.events_applied_now()) {
        if (!a.applied) continue;
        const auto i = static_cast<std::size_t>(a.robot);
        if (a.event.kind == EventKind::RobotJoin) {
            controllers_.resize(static_cast<std::size_t>(trial_.sim().robot_count()));
            driven_.resize(controllers_.size(), algorithm_.empty() ? 1 : 0);
            killed_.resize(controllers_.size(), 0);
            restarts_.resize(controllers_.size(), 0);
            ++restarts_[i];
            if (!driven_[i]) controllers_[i] = make_controller(a.event.robot);
        } else if (a.event.kind == EventKind::RobotFail && a.event.mode == FailMode::Kill) {
            controllers_[i].reset();
            killed_[i] = 1;
            trial_.note_detach(a.robot, "robot_fail (kill) at step " + std::to_string(a.step));
        } else if (a.event.kind == EventKind::RobotRecover && a.event.mode == FailMode::Kill) {
            killed_[i] = 0;
            ++restarts_[i];
            if (!driven_[i]) controllers_[i] = make_controller(a.event.robot);
        }
    }
}

void InProcessTrial::record(TrialRecorder& recorder) {
    recorder_ = &recorder;
    recorder.watch(trial_);
}

void InProcessTrial::step(const DecisionObserver& observe) {
    trial_.start();
    act_on_events();
    if (trial_.finished()) return;
    const Simulation& sim = trial_.sim();
    for (int i = 0; i < sim.robot_count(); ++i) {
        if (!controllers_[static_cast<std::size_t>(i)]) continue;  // killed: no process answers for it
        const std::string& name = trial_.world().robots[static_cast<std::size_t>(i)].name;
        data_.header = {recorder_ ? recorder_->trial_id() : 0, sim.step_index(), name};
        data_.sim_time_s = sim.sim_time_s();
        encode_readings(sim.readings(i), data_);
        const client::Decision& d = controllers_[static_cast<std::size_t>(i)]->step(client::readings_from(data_));
        if (observe) observe(i, d, trial_);
        cmd_.position2d.vx_mps = d.command.forward_mps;
        cmd_.position2d.va_radps = d.command.turn_radps;
        cmd_.gripper.action = client::wire_action(d.command.gripper);
        cmd_.behaviour = client::name_of(d.behaviour);
        if (recorder_) {
            cmd_.header = data_.header;
            recorder_->robot_step(trial_, i, data_, cmd_, *controllers_[static_cast<std::size_t>(i)]);
        }
        trial_.set_command(i, decode_command(cmd_), cmd_.behaviour);
    }
    trial_.step();
    act_on_events();
}

void InProcessTrial::run(std::int64_t max_steps, const DecisionObserver& observe) {
    while (!trial_.finished() && (max_steps < 0 || trial_.step_index() < max_steps)) step(observe);
}

}  // namespace troupe
