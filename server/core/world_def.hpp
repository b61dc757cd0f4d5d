// Plain definition structs for a world: what the YAML loader produces and the
// Simulation consumes. No model reads a file; every field states its unit and
// its default is the study's value or a documented Reading (docs/WORLDS.md).
#pragma once

#include "colour.hpp"
#include "geometry.hpp"
#include "world_event.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace troupe {

struct ArenaDef {
    double width_m = 8.75;   // inner width along x, metres
    double height_m = 8.75;  // inner height along y, metres
};

// An axis-aligned rectangle in the world frame.
struct RectDef {
    double x_min_m = 0.0;
    double x_max_m = 0.0;
    double y_min_m = 0.0;
    double y_max_m = 0.0;

    bool contains(double x, double y) const { return x >= x_min_m && x <= x_max_m && y >= y_min_m && y <= y_max_m; }
    Vec2 centre() const { return {(x_min_m + x_max_m) / 2, (y_min_m + y_max_m) / 2}; }
};

struct PuckDef {
    double x_m = 0.0;
    double y_m = 0.0;
    Colour colour = Colour::Red;
};

struct PuckModelDef {
    double radius_m = 0.05;          // puck radius, metres
    double height_m = 0.06;          // puck height, metres (apparent size in the camera)
    double mass_kg = 0.2;            // puck mass, kilograms
    double floor_damping_per_s = 4.0;  // linear damping that stands for floor friction, 1/s
};

struct RobotDef {
    std::string name;
    Pose2 start;  // world frame
};

struct RobotModelDef {
    double radius_m = 0.15;             // body disc radius (Pioneer 2DX about 0.30 m across), metres
    double mass_kg = 9.0;               // body mass, kilograms
    double max_speed_mps = 0.5;         // forward speed limit (both directions), metres per second
    double max_turn_rate_dps = 90.0;    // turn-rate limit, degrees per second
    double stall_ratio = 0.25;          // stall when measured speed < ratio * commanded speed
};

struct LaserDef {
    int samples = 181;            // beams across the field of view
    double fov_deg = 180.0;       // field of view, centred on the robot's heading, degrees
    double max_range_m = 8.0;     // maximum range, metres
    double noise_sd_m = 0.0;      // Gaussian range noise, standard deviation, metres (0 = exact)
    double offset_m = 0.0;        // laser origin ahead of the robot's centre, metres
};

struct CameraDef {
    double fov_deg = 45.0;         // horizontal field of view, degrees
    double max_range_m = 1.2;      // pucks farther than this are not reported, metres
    int image_width_px = 320;      // image width, pixels
    int image_height_px = 240;     // image height, pixels
    double height_m = 0.25;        // camera height above the floor, metres
    bool occlusion = true;         // walls, robots and nearer pucks hide pucks behind them
    double range_noise_sd_m = 0.0; // Gaussian noise on reported range, metres
};

struct GripperDef {
    double paddle_time_s = 0.3;   // time to open or to close the paddles, seconds
    double lift_time_s = 0.3;     // time to raise or to lower the lift, seconds
    double reach_m = 0.12;        // break-beam zone depth ahead of the body, metres
    double width_m = 0.14;        // gap between open paddles (break-beam zone width), metres
};

// One extra wall inside the arena, as a line segment.
struct WallDef {
    Vec2 from;
    Vec2 to;
};

struct WorldDef {
    std::string name = "world";
    double time_step_s = 0.1;        // simulated seconds per step (SPEC section 2)
    double time_limit_s = 43200.0;   // the safety net: a trial still running here is truncated, seconds (12 h)
    int physics_substeps = 1;        // Box2D steps per simulation step
    ArenaDef arena;
    std::vector<WallDef> walls;      // interior walls, besides the four arena walls
    RectDef home;                    // the home region
    PuckModelDef puck_model;
    std::vector<PuckDef> pucks;      // in index order; a grid is expanded by the loader
    RobotModelDef robot_model;
    std::vector<RobotDef> robots;
    LaserDef laser;
    CameraDef camera;
    GripperDef gripper;
    std::vector<WorldEvent> events;  // changes during the trial, in the file's order (applied by step, then that order)

    std::int64_t time_limit_steps() const {
        return static_cast<std::int64_t>(time_limit_s / time_step_s + 0.5);
    }
    std::array<int, kColourCount> puck_totals() const {
        std::array<int, kColourCount> totals{};
        for (const auto& p : pucks) ++totals[index_of(p.colour)];
        return totals;
    }
};

// Lays out counts[colour] pucks on a columns x rows grid that fills region
// (cell centres), colours shuffled by a stream seeded with shuffle_seed.
// Cells beyond the puck count stay empty; the caller checks the grid is big enough.
std::vector<PuckDef> lay_out_puck_grid(const RectDef& region, int columns, int rows,
                                       const std::array<int, kColourCount>& counts,
                                       std::uint64_t shuffle_seed);

}  // namespace troupe
