#include "inprocess_trial.hpp"

#include "lcm_codec.hpp"
#include "robot_link.hpp"

namespace troupe {

InProcessTrial::InProcessTrial(const WorldDef& world, const std::string& algorithm, std::uint64_t seed,
                               const client::ControllerParams& params, TrialOptions options)
    : trial_(world, seed, std::move(options)) {
    // As troupe-robot does: the home region from the server (the attach reply), unless the parameter file gives one.
    const client::HomeRegion home = params.home_override
                                        ? params.home
                                        : client::HomeRegion{world.home.x_min_m, world.home.x_max_m, world.home.y_min_m,
                                                             world.home.y_max_m};
    for (const RobotDef& r : world.robots)
        controllers_.push_back(
            std::make_unique<client::Controller>(r.name, client::make_algorithm(algorithm, params), params, home, seed));
}

void InProcessTrial::record(TrialRecorder& recorder) {
    recorder_ = &recorder;
    trial_.add_hook(recorder);
}

void InProcessTrial::step(const DecisionObserver& observe) {
    trial_.start();
    if (trial_.finished()) return;
    const Simulation& sim = trial_.sim();
    for (int i = 0; i < sim.robot_count(); ++i) {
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
}

void InProcessTrial::run(std::int64_t max_steps, const DecisionObserver& observe) {
    while (!trial_.finished() && (max_steps < 0 || trial_.step_index() < max_steps)) step(observe);
}

}  // namespace troupe
