// Plain definition structs for a world: what the YAML loader produces and the
// Simulation consumes. No model reads a file; every field states its unit and
// its default is the study's value or a documented Reading (docs/WORLDS.md).
#pragma once

#include "beacon.hpp"
#include "colour.hpp"
#include "devices/device_set.hpp"
#include "geometry.hpp"
#include "world_event.hpp"

#include <array>
#include <cstdint>
#include <optional>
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
    Pose2 start;    // world frame
    int model = 0;  // index into WorldDef::models(): 0 is the default model
    int fiducial_id = 0;  // what fiducial finders read for it; 0: its index + 1 (fiducial_id_of)
};

// The id a fiducial finder reads for the robot of that index.
inline int fiducial_id_of(const RobotDef& robot, int index) { return robot.fiducial_id > 0 ? robot.fiducial_id : index + 1; }

// A robot's body: a disc driven like a differential-drive base.
struct RobotBodyDef {
    double radius_m = 0.15;             // body disc radius (Pioneer 2DX about 0.30 m across), metres
    double mass_kg = 9.0;               // body mass, kilograms
    double max_speed_mps = 0.5;         // forward speed limit (both directions), metres per second
    double max_turn_rate_dps = 90.0;    // turn-rate limit, degrees per second
    double stall_ratio = 0.25;          // stall when measured speed < ratio * commanded speed
};

// A kind of robot: its body and the devices it carries (devices/device_set.hpp).
struct RobotModel {
    std::string name;
    RobotBodyDef body;
    DeviceDefs devices;
};

inline constexpr const char* kDefaultModelName = "default";

// One extra wall inside the arena, as a line segment.
struct WallDef {
    Vec2 from;
    Vec2 to;
};

// A floor plan: an occupancy grid decoded from an image (the io layer reads
// the file; the core never does). Occupied pixels are static walls.
struct FloorPlanDef {
    int width_px = 0;
    int height_px = 0;
    std::vector<std::uint8_t> occupied;  // width_px * height_px, 1 = wall; row 0 = top (largest y)
    double size_x_m = 0.0;    // width the whole image spans, metres
    double size_y_m = 0.0;    // height the whole image spans, metres
    double origin_x_m = 0.0;  // world position of the image's lower-left corner, metres
    double origin_y_m = 0.0;

    bool occupied_at(int col, int row) const {
        return occupied[static_cast<std::size_t>(row) * static_cast<std::size_t>(width_px) + static_cast<std::size_t>(col)] != 0;
    }
};

// Obstacles, movable objects and extra homes (docs/WORLDS.md "Obstacles, objects and homes").
// A static shape that never moves: a simple polygon (convex or not) or a circle.
struct ObstacleDef {
    enum class Shape : std::uint8_t { Polygon, Circle };
    Shape shape = Shape::Polygon;
    std::vector<Vec2> vertices;  // polygon: 3 or more, world frame, metres, either winding
    Vec2 centre{0.0, 0.0};       // circle: centre, metres
    double radius_m = 0.0;       // circle: radius, metres
};

// A kind of movable object that robots push (a box or a disc).
struct ObjectKindDef {
    enum class Shape : std::uint8_t { Box, Disc };
    std::string name;
    Shape shape = Shape::Box;
    double length_m = 0.4;              // box: along its heading, metres
    double width_m = 0.3;               // box: across it, metres
    double radius_m = 0.2;              // disc: radius, metres
    double mass_kg = 5.0;               // mass, kilograms
    double friction = 0.3;              // Box2D friction coefficient
    double floor_damping_per_s = 4.0;   // linear and angular damping standing for floor friction, 1/s
    std::optional<std::int32_t> colour_rgb;  // 0xRRGGBB blobfinders report; none: they do not see it
    // Half the largest extent: a disc about the centre holds the whole object.
    double bound_radius_m() const {
        return shape == Shape::Disc ? radius_m : 0.5 * std::hypot(length_m, width_m);
    }
};

// One movable object: its kind (index into WorldDef::object_kinds) and start pose.
struct ObjectDef {
    int kind = 0;
    Pose2 start;
};

struct WorldDef {
    std::string name = "world";
    double time_step_s = 0.1;        // simulated seconds per step (SPEC section 2)
    double time_limit_s = 43200.0;   // the safety net: a trial still running here is truncated, seconds (12 h)
    int physics_substeps = 1;        // Box2D steps per simulation step
    ArenaDef arena;
    std::vector<WallDef> walls;      // interior walls, besides the four arena walls
    std::optional<FloorPlanDef> floor_plan;  // dark pixels of an image as static walls (core/floor_plan.hpp)
    RectDef home;                    // the home region
    PuckModelDef puck_model;
    std::vector<PuckDef> pucks;      // in index order; a grid is expanded by the loader
    std::vector<RobotDef> robots;
    std::vector<BeaconDef> beacons;  // markers without a body, for fiducial finders (beacon.hpp)
    // The default model: the robot of the study, from the robot, laser, camera
    // and gripper sections. A world without robot_models has only this one.
    RobotBodyDef robot_model;
    LaserDef laser;
    CameraDef camera;
    GripperDef gripper;
    std::vector<RobotModel> robot_models;  // the robot_models section, after the default one
    std::vector<WorldEvent> events;  // changes during the trial, in the file's order (applied by step, then that order)
    std::vector<ObstacleDef> obstacles;        // static shapes, in the file's order
    std::vector<ObjectKindDef> object_kinds;   // kinds of movable object
    std::vector<ObjectDef> objects;            // movable objects, bodies made after robots and pucks
    std::vector<RectDef> homes;                // home regions besides `home`

    // True when (x, y) lies in `home` or in one of `homes`: a puck released there is deposited.
    bool in_a_home(double x, double y) const {
        if (home.contains(x, y)) return true;
        for (const RectDef& h : homes)
            if (h.contains(x, y)) return true;
        return false;
    }

    std::int64_t time_limit_steps() const {
        return static_cast<std::int64_t>(time_limit_s / time_step_s + 0.5);
    }
    // Every model a robot may name: the default model first, then robot_models.
    std::vector<RobotModel> models() const;
    // The index into models() of the model of that name, or -1.
    int model_index(const std::string& name) const;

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
