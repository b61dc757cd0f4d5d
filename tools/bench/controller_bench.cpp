// troupe-bench-controllers: the cost of one controller decision (conditions,
// arbitration, behaviour) per robot-step, and whole in-process env1 trials
// (troupe::InProcessTrial, to their end), for each algorithm. Prints
// "key: value" lines (docs/PERFORMANCE.md).
#include "cli_parse.hpp"
#include "inprocess_trial.hpp"
#include "lcm_codec.hpp"
#include "world_loader.hpp"
#include "main_guard.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The readings every robot saw during the first steps of a trial, as its controller receives them.
std::vector<troupe::client::Readings> sample_readings(const troupe::WorldDef& world, const std::string& algorithm, int steps) {
    troupe::InProcessTrial trial(world, algorithm, 99);
    std::vector<troupe::client::Readings> out;
    troupe_lcm::robot_data_t msg{};
    trial.run(steps, [&](int i, const troupe::client::Decision&, const troupe::Trial& t) {
        troupe::encode_readings(t.sim().readings(i), msg);
        out.push_back(troupe::client::readings_from(msg));
    });
    return out;
}

}  // namespace

// main's body; main below runs it inside run_main (common/main_guard.hpp).
static int program_main(int argc, char** argv) {
    CLI::App app{"troupe-bench-controllers: controller decision cost and in-process trials"};
    std::string world_path;
    int trials = 3;
    app.add_option("--world", world_path, "World file")->required();
    app.add_option("--trials", trials, "Trials per algorithm")->capture_default_str();
    TROUPE_CLI_PARSE(app, argc, argv)
    const troupe::WorldDef world = troupe::load_world_file(world_path);

    for (const std::string& algorithm : troupe::client::algorithm_names()) {
        // Decisions replayed on recorded readings: the controller alone.
        const auto samples = sample_readings(world, algorithm, 2000);
        troupe::client::Controller controller("robot0", troupe::client::make_algorithm(algorithm, {}), {},
                                              {world.home.x_min_m, world.home.x_max_m, world.home.y_min_m, world.home.y_max_m}, 1);
        const int rounds = 20;
        const auto d0 = Clock::now();
        for (int k = 0; k < rounds; ++k)
            for (const auto& r : samples) controller.step(r);
        const double decide_s = seconds_since(d0);

        double wall_s = 0.0, util = 0.0;
        long steps = 0;
        for (int t = 0; t < trials; ++t) {
            troupe::InProcessTrial trial(world, algorithm, static_cast<std::uint64_t>(t + 1));
            const auto t0 = Clock::now();
            trial.run();
            wall_s += seconds_since(t0);
            steps += trial.sim().step_index();
            util += trial.sim().metric().util_final();
        }
        const char* a = algorithm.c_str();
        std::printf("controller_%s_decision_us: %.2f\n", a, 1e6 * decide_s / static_cast<double>(rounds * samples.size()));
        std::printf("inprocess_%s_steps_per_s: %.0f\n", a, static_cast<double>(steps) / wall_s);
        std::printf("inprocess_%s_realtime_factor: %.0f\n", a, static_cast<double>(steps) * world.time_step_s / wall_s);
        std::printf("inprocess_%s_mean_steps: %.0f\n", a, static_cast<double>(steps) / trials);
        std::printf("inprocess_%s_mean_util_final: %.1f\n", a, util / trials);
    }
    return 0;
}

int main(int argc, char** argv) {
    return troupe::run_main("troupe-bench-controllers", [&] { return program_main(argc, argv); });
}
