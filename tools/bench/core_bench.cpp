// troupe-bench-core: steps per second of the simulation core, in-process,
// with the scripted wander pilot on every robot (its cost is included).
// Prints one "key: value" line per figure (keys in docs/PERFORMANCE.md).
//   troupe-bench-core --world worlds/env1.yaml --steps 20000
//   troupe-bench-core --robots 256 --steps 500     (a proportionally larger arena)
#include "cli_parse.hpp"
#include "bench_worlds.hpp"
#include "scripted_pilot.hpp"
#include "simulation.hpp"
#include "world_loader.hpp"
#include "main_guard.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sys/resource.h>

// main's body; main below runs it inside run_main (common/main_guard.hpp).
static int program_main(int argc, char** argv) {
    CLI::App app{"troupe-bench-core: in-process simulation core throughput"};
    std::string world_path;
    int robots = 0;
    long steps = 10000;
    app.add_option("--world", world_path, "World file to run");
    app.add_option("--robots", robots, "Instead of a world: N robots in a proportionally larger arena");
    app.add_option("--steps", steps, "Steps to time")->capture_default_str();
    TROUPE_CLI_PARSE(app, argc, argv)
    if (world_path.empty() == (robots == 0)) {
        std::fprintf(stderr, "troupe-bench-core: give exactly one of --world or --robots\n");
        return 2;
    }
    troupe::WorldDef w = robots > 0 ? troupe::bench::scale_world(robots) : troupe::load_world_file(world_path);
    w.time_limit_s = 1e9;
    troupe::Simulation sim(w, 1);
    const int n = sim.robot_count();

    const auto t0 = std::chrono::steady_clock::now();
    double pilot_s = 0.0;
    for (long k = 0; k < steps; ++k) {
        const auto p0 = std::chrono::steady_clock::now();
        for (int i = 0; i < n; ++i) {
            const troupe::RobotReadings& r = sim.readings(i);
            troupe::test::PilotInput in{r.gps.x_m, r.gps.y_m, r.gps.yaw_rad, r.gripper.break_beam, 1, 1, r.laser.ranges_m};
            const auto out = troupe::test::wander(in, 0.05 * (i % 7) - 0.15);
            sim.set_command(i, {out.forward_mps, out.turn_radps, troupe::GripperAction::None});
        }
        pilot_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - p0).count();
        sim.step();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const char* tag = robots > 0 ? "core_scale" : "core_world";
    std::printf("%s_world: %s\n", tag, w.name.c_str());
    std::printf("%s_robots: %d\n", tag, n);
    std::printf("%s_pucks: %d\n", tag, sim.puck_count());
    std::printf("%s_steps: %ld\n", tag, steps);
    std::printf("%s_steps_per_s: %.0f\n", tag, static_cast<double>(steps) / wall);
    std::printf("%s_robot_steps_per_s: %.0f\n", tag, static_cast<double>(steps * n) / wall);
    std::printf("%s_realtime_factor: %.0f\n", tag, static_cast<double>(steps) * w.time_step_s / wall);
    std::printf("%s_pilot_share: %.3f\n", tag, pilot_s / wall);
    std::printf("%s_peak_rss_mib: %.1f\n", tag, static_cast<double>(usage.ru_maxrss) / 1024.0);
    return 0;
}

int main(int argc, char** argv) {
    return troupe::run_main("troupe-bench-core", [&] { return program_main(argc, argv); });
}
