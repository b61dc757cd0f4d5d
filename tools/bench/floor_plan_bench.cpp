// troupe-bench-floor-plan: what a floor plan costs. Loads a world with a
// floor_plan (the image decoded, thresholded, checked), builds its
// Simulation (rectangles for Box2D, outline and wall index for the sensors),
// and steps it with the scripted wander pilot on every robot. Then the same
// walls written as segments in a YAML world (walls: the plan's outline, no
// image), loaded and stepped alike; and one laser scan among those walls
// through the wall index and testing every wall. Prints "key: value" lines (docs/PERFORMANCE.md).
//   troupe-bench-floor-plan --world worlds/building.yaml --steps 2000
#include "cli_parse.hpp"
#include "devices/laser.hpp"
#include "sensor_scene.hpp"
#include "floor_plan.hpp"
#include "main_guard.hpp"
#include "scripted_pilot.hpp"
#include "simulation.hpp"
#include "world_loader.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double steps_per_s(troupe::Simulation& sim, long steps) {
    const int n = sim.robot_count();
    const auto t0 = Clock::now();
    for (long k = 0; k < steps; ++k) {
        for (int i = 0; i < n; ++i) {
            const troupe::RobotReadings& r = sim.readings(i);
            troupe::test::PilotInput in{r.gps.x_m, r.gps.y_m, r.gps.yaw_rad, r.gripper.break_beam, 1, 1, r.laser.ranges_m};
            const auto out = troupe::test::wander(in, 0.05 * (i % 7) - 0.15);
            sim.set_command(i, {out.forward_mps, out.turn_radps, troupe::GripperAction::None});
        }
        sim.step();
    }
    return static_cast<double>(steps) / seconds_since(t0);
}

// The world file's text with floor_plan replaced by walls: the plan's outline segments.
std::string as_segments(const std::string& text, const troupe::WorldDef& w, const std::vector<troupe::Segment>& outline) {
    std::istringstream in(text);
    std::ostringstream out;
    out << std::setprecision(17);
    std::string line;
    bool in_plan = false;
    while (std::getline(in, line)) {
        if (line.rfind("floor_plan:", 0) == 0) { in_plan = true; continue; }
        if (in_plan && !line.empty() && (line[0] == ' ' || line[0] == '#')) continue;
        in_plan = false;
        out << line << "\n";
    }
    out << "arena: {width_m: " << w.arena.width_m << ", height_m: " << w.arena.height_m << "}\nwalls:\n";
    for (const auto& s : outline)
        out << "  - {from: [" << s.a.x() << ", " << s.a.y() << "], to: [" << s.b.x() << ", " << s.b.y() << "]}\n";
    return out.str();
}

// One 181-beam laser scan among the plan's outline walls, from points on the floor, microseconds:
// through the wall index, and testing every wall (as the sensors did before it).
std::pair<double, double> laser_scan_us(const troupe::WorldDef& w, const std::vector<troupe::Segment>& outline) {
    troupe::SensorScene indexed(w.arena.width_m, w.arena.height_m, 1.0, 0.5);
    indexed.interior_walls = outline;
    troupe::SensorScene scanned = indexed;  // no index: every wall
    indexed.index_walls();
    std::vector<troupe::Pose2> poses;
    troupe::Stream pick(1, "bench/poses");
    while (poses.size() < 256) {
        const troupe::Pose2 p{pick.uniform(0.0, w.arena.width_m), pick.uniform(0.0, w.arena.height_m), pick.uniform(-3.14, 3.14)};
        if (!troupe::disc_meets_plan(*w.floor_plan, p.position(), 0.15)) poses.push_back(p);
    }
    const troupe::LaserDef laser;
    troupe::LaserScan out;
    auto time_us = [&](const troupe::SensorScene& scene) {
        const auto t0 = Clock::now();
        int scans = 0;
        for (int round = 0; round < 20; ++round)
            for (const troupe::Pose2& p : poses) {
                troupe::sense(laser, {scene, -1, p, 0.15, nullptr}, out);
                ++scans;
            }
        return 1e6 * seconds_since(t0) / scans;
    };
    return {time_us(indexed), time_us(scanned)};
}

}  // namespace

// main's body; main below runs it inside run_main (common/main_guard.hpp).
static int program_main(int argc, char** argv) {
    CLI::App app{"troupe-bench-floor-plan: a floor plan's load time, shapes and steps per second, against the same walls as segments"};
    std::string world_path;
    long steps = 2000;
    std::string tag = "plan";
    app.add_option("--world", world_path, "World file with a floor_plan")->required();
    app.add_option("--steps", steps, "Steps to time")->capture_default_str();
    app.add_option("--tag", tag, "Prefix of the printed keys")->capture_default_str();
    TROUPE_CLI_PARSE(app, argc, argv)

    auto t0 = Clock::now();
    troupe::WorldDef w = troupe::load_world_file(world_path);
    const double load_s = seconds_since(t0);
    if (!w.floor_plan) {
        std::fprintf(stderr, "troupe-bench-floor-plan: %s has no floor_plan\n", world_path.c_str());
        return 2;
    }
    w.time_limit_s = 1e9;
    t0 = Clock::now();
    troupe::Simulation sim(w, 1);
    const double build_s = seconds_since(t0);
    const std::size_t rects = troupe::merge_occupied(*w.floor_plan).size();
    const std::vector<troupe::Segment> outline = troupe::outline_segments(*w.floor_plan);
    const double plan_steps_per_s = steps_per_s(sim, steps);
    const auto [scan_indexed_us, scan_every_wall_us] = laser_scan_us(w, outline);

    std::ifstream in(world_path);
    std::stringstream text;
    text << in.rdbuf();
    const std::string yaml = as_segments(text.str(), w, outline);
    t0 = Clock::now();
    troupe::WorldDef ws = troupe::load_world_text(yaml, world_path + " (as segments)");
    const double segments_load_s = seconds_since(t0);
    ws.time_limit_s = 1e9;
    t0 = Clock::now();
    troupe::Simulation sim_segments(ws, 1);
    const double segments_build_s = seconds_since(t0);
    const double segments_steps_per_s = steps_per_s(sim_segments, steps);

    const char* k = tag.c_str();
    std::printf("%s_world: %s\n", k, w.name.c_str());
    std::printf("%s_image_px: %dx%d\n", k, w.floor_plan->width_px, w.floor_plan->height_px);
    std::printf("%s_robots: %d\n", k, sim.robot_count());
    std::printf("%s_rectangles: %zu\n", k, rects);
    std::printf("%s_outline_segments: %zu\n", k, outline.size());
    std::printf("%s_load_ms: %.1f\n", k, 1000 * load_s);
    std::printf("%s_build_ms: %.1f\n", k, 1000 * build_s);
    std::printf("%s_steps: %ld\n", k, steps);
    std::printf("%s_steps_per_s: %.0f\n", k, plan_steps_per_s);
    std::printf("%s_laser_scan_us: %.2f\n", k, scan_indexed_us);
    std::printf("%s_laser_scan_every_wall_us: %.2f\n", k, scan_every_wall_us);
    std::printf("%s_as_segments_yaml_kib: %.0f\n", k, static_cast<double>(yaml.size()) / 1024.0);
    std::printf("%s_as_segments_load_ms: %.1f\n", k, 1000 * segments_load_s);
    std::printf("%s_as_segments_build_ms: %.1f\n", k, 1000 * segments_build_s);
    std::printf("%s_as_segments_steps_per_s: %.0f\n", k, segments_steps_per_s);
    return 0;
}

int main(int argc, char** argv) {
    return troupe::run_main("troupe-bench-floor-plan", [&] { return program_main(argc, argv); });
}
