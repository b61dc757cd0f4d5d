// troupe-bench-soak: many in-process trials in one process, each with its own
// random world events (robots failing, recovering and joining, pucks moved,
// added and removed), to show that a long sweep neither leaks nor slows down.
// Prints trials per second and resident memory after the first tenth of the
// trials and at the end (docs/PERFORMANCE.md). Not a test: it measures.
//   troupe-bench-soak --world worlds/env1.yaml --trials 1000
#include "cli_parse.hpp"
#include "inprocess_trial.hpp"
#include "rng.hpp"
#include "world_loader.hpp"
#include "main_guard.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sys/resource.h>
#include <unistd.h>

namespace {

double resident_mib() {
    std::ifstream statm("/proc/self/statm");
    long pages = 0, resident = 0;
    statm >> pages >> resident;
    return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double peak_mib() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// Up to six events of any kind at random times in the first 500 s, on the robots and pucks the world has.
std::vector<troupe::WorldEvent> random_events(const troupe::WorldDef& w, std::uint64_t seed) {
    using namespace troupe;
    Stream r(seed, "soak-events");
    std::vector<WorldEvent> out;
    const int n = static_cast<int>(r.below(7));
    int joined = 0;
    for (int k = 0; k < n; ++k) {
        WorldEvent e;
        e.step = static_cast<std::int64_t>(r.below(5000));
        e.kind = kEventKinds[r.below(kEventKinds.size())];
        e.robot = w.robots[r.below(w.robots.size())].name;
        e.mode = r.below(2) ? FailMode::Kill : FailMode::Stop;
        e.pucks = static_cast<PuckSet>(r.below(3));
        e.puck = static_cast<int>(r.below(w.pucks.size()));
        e.colour = kColours[r.below(3)];
        e.placement = r.below(2) ? Placement::Random : Placement::Pose;
        if (e.kind == EventKind::RobotJoin) {
            e.robot = "joiner" + std::to_string(joined++);
            e.placement = r.below(2) ? Placement::StartLine : Placement::Random;
        }
        if (e.pucks != PuckSet::One && e.placement == Placement::Pose) e.placement = Placement::Random;
        e.pose = {r.uniform(1.5, w.arena.width_m - 0.5), r.uniform(0.5, w.arena.height_m - 0.5), 0.0};
        out.push_back(e);
    }
    std::stable_sort(out.begin(), out.end(), [](const WorldEvent& a, const WorldEvent& b) { return a.step < b.step; });
    return out;
}

}  // namespace

// main's body; main below runs it inside run_main (common/main_guard.hpp).
static int program_main(int argc, char** argv) {
    CLI::App app{"troupe-bench-soak: many in-process trials with random world events; throughput and memory over time"};
    std::string world_path;
    int trials = 1000;
    double time_limit_s = 600;
    app.add_option("--world", world_path, "World file")->required();
    app.add_option("--trials", trials, "Trials to run")->capture_default_str();
    app.add_option("--time-limit-s", time_limit_s, "Each trial's time limit")->capture_default_str();
    TROUPE_CLI_PARSE(app, argc, argv)
    troupe::WorldDef world = troupe::load_world_file(world_path);
    world.time_limit_s = time_limit_s;
    const char* algorithms[] = {"standard", "timer", "probabilistic"};

    using Clock = std::chrono::steady_clock;
    const int warm = std::max(1, trials / 10);
    auto t0 = Clock::now(), t_warm = t0;
    double rss_warm = 0;
    long steps = 0, steps_warm = 0, events = 0;
    for (int t = 0; t < trials; ++t) {
        troupe::WorldDef w = world;
        w.events = random_events(world, static_cast<std::uint64_t>(t));
        troupe::InProcessTrial trial(w, algorithms[t % 3], static_cast<std::uint64_t>(t + 1));
        trial.run();
        steps += trial.sim().step_index();
        events += static_cast<long>(trial.trial().events_applied().size());
        if (t + 1 == warm) {
            t_warm = Clock::now();
            rss_warm = resident_mib();
            steps_warm = steps;
        }
    }
    const auto t1 = Clock::now();
    const double first = std::chrono::duration<double>(t_warm - t0).count();
    const double rest = std::chrono::duration<double>(t1 - t_warm).count();
    const double rss_end = resident_mib();
    std::printf("soak_trials: %d\n", trials);
    std::printf("soak_events_applied: %ld\n", events);
    std::printf("soak_first_tenth_trials_per_s: %.1f\n", warm / first);
    std::printf("soak_rest_trials_per_s: %.1f\n", (trials - warm) / std::max(rest, 1e-9));
    std::printf("soak_first_tenth_steps_per_s: %.0f\n", static_cast<double>(steps_warm) / first);
    std::printf("soak_rest_steps_per_s: %.0f\n", static_cast<double>(steps - steps_warm) / std::max(rest, 1e-9));
    std::printf("soak_rss_after_first_tenth_mib: %.1f\n", rss_warm);
    std::printf("soak_rss_end_mib: %.1f\n", rss_end);
    std::printf("soak_rss_growth_mib: %.1f\n", rss_end - rss_warm);
    std::printf("soak_peak_rss_mib: %.1f\n", peak_mib());
    return 0;
}

int main(int argc, char** argv) {
    return troupe::run_main("troupe-bench-soak", [&] { return program_main(argc, argv); });
}
