// The read-only view of the world that the sensor models see at a step
// boundary: wall segments, robot and puck discs, and grids to find them;
// obstacle circles and movable objects (scene_shapes.hpp casts rays at them).
// The Simulation fills it after physics; the models never touch Box2D.
#pragma once

#include "beacon.hpp"
#include "colour.hpp"
#include "geometry.hpp"
#include "spatial_grid.hpp"

#include <cstdint>
#include <vector>

namespace troupe {

struct SceneDisc {
    Vec2 centre;
    double radius_m = 0.0;
};

// A movable object where it is at this step: a box (half extents along and
// across its heading) or a disc.
struct SceneObject {
    Pose2 pose;
    bool box = true;
    double half_length_m = 0.0, half_width_m = 0.0;  // box
    double radius_m = 0.0;          // disc: its radius; box: half its diagonal (a disc that holds it)
    std::int32_t colour_rgb = -1;   // 0xRRGGBB blobfinders report; -1: they do not see it
};

struct SensorScene {
    double arena_width_m = 0.0;
    double arena_height_m = 0.0;
    std::vector<Segment> interior_walls;  // the arena's own four walls are handled analytically

    std::vector<double> robot_radii_m;  // each robot's disc (its model's body)
    double max_robot_radius_m = 0.0;    // the largest of them: grid queries reach this far beyond a point
    std::vector<Vec2> robot_positions;
    std::vector<double> robot_yaws_rad;       // each robot's heading (world frame)
    std::vector<int> robot_fiducial_ids;      // what a fiducial finder reads for each robot
    std::vector<std::uint8_t> robot_present;  // every robot is present; kept for the grid
    SpatialGrid robot_grid;

    double puck_radius_m = 0.0;
    double puck_height_m = 0.0;
    std::vector<Vec2> puck_positions;
    std::vector<Colour> puck_colours;
    std::vector<std::uint8_t> puck_visible;   // in the arena and not held by a gripper
    SpatialGrid puck_grid;

    std::vector<BeaconDef> beacons;  // markers without a body, fixed for the trial (beacon.hpp)

    // Obstacles: polygon edges are in interior_walls; circles are here, fixed for the trial.
    std::vector<SceneDisc> static_discs;
    std::vector<SceneObject> objects;  // movable objects, refreshed every step (empty in most worlds)

    SensorScene(double width_m, double height_m, double robot_cell_m, double puck_cell_m)
        : arena_width_m(width_m), arena_height_m(height_m),
          robot_grid(width_m, height_m, robot_cell_m), puck_grid(width_m, height_m, puck_cell_m) {}
};

}  // namespace troupe
