// troupe-bench-controllers: the cost of one controller decision (conditions,
// arbitration, behaviour) per robot-step, and whole in-process env1 trials,
// for each algorithm. Prints "key: value" lines (docs/PERFORMANCE.md).
#include "inprocess_trial.hpp"
#include "world_loader.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>

int main(int argc, char** argv) {
    CLI::App app{"troupe-bench-controllers: controller decision cost and in-process trials"};
    std::string world_path;
    int trials = 3;
    app.add_option("--world", world_path, "World file")->required();
    app.add_option("--trials", trials, "Trials per algorithm")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    const troupe::WorldDef world = troupe::load_world_file(world_path);

    for (const std::string& algorithm : troupe::client::algorithm_names()) {
        double decide_s = 0.0, wall_s = 0.0, util = 0.0;
        long decisions = 0, steps = 0;
        for (int t = 0; t < trials; ++t) {
            troupe::test::InProcessTrial trial(world, algorithm, static_cast<std::uint64_t>(t + 1));
            troupe::Simulation& sim = trial.sim();
            troupe_lcm::robot_data_t msg;
            const auto t0 = std::chrono::steady_clock::now();
            while (!sim.finished()) {
                for (int i = 0; i < sim.robot_count(); ++i) {
                    troupe::encode_readings(sim.readings(i), msg);
                    const auto readings = troupe::client::readings_from(msg);
                    const auto d0 = std::chrono::steady_clock::now();
                    const auto& d = trial.controller(i).step(readings);
                    decide_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - d0).count();
                    ++decisions;
                    sim.set_command(i, {d.command.forward_mps, d.command.turn_radps,
                                        static_cast<troupe::GripperAction>(d.command.gripper)});
                }
                sim.step();
            }
            wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            steps += sim.step_index();
            util += sim.metric().util_final();
        }
        const char* a = algorithm.c_str();
        std::printf("controller_%s_decision_us: %.2f\n", a, 1e6 * decide_s / static_cast<double>(decisions));
        std::printf("inprocess_%s_steps_per_s: %.0f\n", a, static_cast<double>(steps) / wall_s);
        std::printf("inprocess_%s_realtime_factor: %.0f\n", a, static_cast<double>(steps) * world.time_step_s / wall_s);
        std::printf("inprocess_%s_mean_util_final: %.1f\n", a, util / trials);
    }
    return 0;
}
