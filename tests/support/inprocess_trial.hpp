// Runs a whole trial in one process: the simulation core and one Controller
// per robot, connected through the very wire types the server and robots use
// (core readings -> robot_data_t -> client readings), minus the sockets.
// For tests and benchmarks of the controllers; scenario tests use real processes.
#pragma once

#include "controller.hpp"
#include "lcm_codec.hpp"
#include "simulation.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace troupe::test {

class InProcessTrial {
public:
    InProcessTrial(const WorldDef& world, const std::string& algorithm, std::uint64_t seed,
                   const client::ControllerParams& params = {})
        : sim_(world, seed) {
        const client::HomeRegion home{world.home.x_min_m, world.home.x_max_m, world.home.y_min_m, world.home.y_max_m};
        for (const RobotDef& r : world.robots)
            controllers_.push_back(std::make_unique<client::Controller>(r.name, client::make_algorithm(algorithm, params),
                                                                        params, home, seed));
    }

    // Steps until the trial ends or max_steps; on_decision sees every robot's decision.
    void run(std::int64_t max_steps = -1,
             const std::function<void(int, const client::Decision&, const Simulation&)>& on_decision = {}) {
        troupe_lcm::robot_data_t msg;
        while (!sim_.finished() && (max_steps < 0 || sim_.step_index() < max_steps)) {
            for (int i = 0; i < sim_.robot_count(); ++i) {
                msg.header.step = sim_.step_index();
                encode_readings(sim_.readings(i), msg);
                const client::Decision& d = controllers_[static_cast<std::size_t>(i)]->step(client::readings_from(msg));
                if (on_decision) on_decision(i, d, sim_);
                sim_.set_command(i, {d.command.forward_mps, d.command.turn_radps, static_cast<GripperAction>(d.command.gripper)});
            }
            sim_.step();
        }
    }

    const Simulation& sim() const { return sim_; }
    Simulation& sim() { return sim_; }
    client::Controller& controller(int i) { return *controllers_[static_cast<std::size_t>(i)]; }

private:
    Simulation sim_;
    std::vector<std::unique_ptr<client::Controller>> controllers_;
};

}  // namespace troupe::test
