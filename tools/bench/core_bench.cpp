// troupe-bench-core: steps per second of the simulation core, in-process,
// with the scripted wander pilot on every robot (its cost is included).
// Prints one "key: value" line per figure (keys in docs/PERFORMANCE.md).
//   troupe-bench-core --world worlds/env1.yaml --steps 20000
//   troupe-bench-core --robots 256 --steps 500     (a proportionally larger arena)
//   troupe-bench-core --robots 1024 --threads 2 --profile   (sensing on 2 threads; time per phase)
#include "cli_parse.hpp"
#include "bench_worlds.hpp"
#include "scripted_pilot.hpp"
#include "simulation.hpp"
#include "worker_pool.hpp"
#include "world_loader.hpp"
#include "main_guard.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <algorithm>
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
    int threads = 1;
    bool profile = false;
    app.add_option("--threads", threads, "Threads for sensing, the caller's included (0: the machine's cores)")
        ->capture_default_str()->check(CLI::Range(0, 1024));
    app.add_flag("--profile", profile, "Also time each phase of the step (with --threads 1, each device) and print it");
    TROUPE_CLI_PARSE(app, argc, argv)
    if (world_path.empty() == (robots == 0)) {
        std::fprintf(stderr, "troupe-bench-core: give exactly one of --world or --robots\n");
        return 2;
    }
    troupe::WorldDef w = robots > 0 ? troupe::bench::scale_world(robots) : troupe::load_world_file(world_path);
    w.time_limit_s = 1e9;
    troupe::Simulation sim(w, 1);
    sim.set_threads(threads == 0 ? troupe::machine_threads() : threads);
    troupe::StepProfile phases;
    if (profile) sim.set_profile(&phases);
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
    std::printf("%s_threads: %d\n", tag, sim.threads());
    if (profile) {
        // Microseconds per step in each phase, and its share of the whole step (the pilot's included).
        const double per_step_us = 1e6 / static_cast<double>(std::max<std::int64_t>(1, phases.steps));
        const struct { const char* name; double s; } rows[] = {
            {"pilot", pilot_s},           {"actuate", phases.actuate_s},   {"physics", phases.physics_s},
            {"bookkeeping", phases.bookkeeping_s}, {"sensing", phases.sensing_s}, {"laser", phases.laser_s},
            {"blobfinder", phases.blobfinder_s},   {"gripper", phases.gripper_s}, {"other_devices", phases.other_devices_s}};
        for (const auto& row : rows) {
            std::printf("%s_phase_%s_us_per_step: %.2f\n", tag, row.name, row.s * per_step_us);
            std::printf("%s_phase_%s_share: %.3f\n", tag, row.name, row.s / wall);
        }
    }
    return 0;
}

int main(int argc, char** argv) {
    return troupe::run_main("troupe-bench-core", [&] { return program_main(argc, argv); });
}
