// The read-only view of the world that the sensor models see at a step
// boundary: wall segments, robot and puck discs, and grids to find them;
// obstacle circles and movable objects (scene_shapes.hpp casts rays at them).
// The Simulation fills it after physics; the models never touch Box2D.
#pragma once

#include "beacon.hpp"
#include "colour.hpp"
#include "geometry.hpp"
#include "spatial_grid.hpp"
#include "wall_index.hpp"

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
    WallIndex wall_index;                 // over interior_walls, built once they are all in (index_walls)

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

    void index_walls() { wall_index.build(interior_walls, arena_width_m, arena_height_m); }

    // Calls visit(wall) for each interior wall that may lie within reach of centre (and some
    // beyond it): through the index, or over every wall when walls were added since it was built.
    template <class Visit>
    void for_each_wall_near(const Vec2& centre, double reach, Visit&& visit) const {
        if (interior_walls.empty()) return;
        if (wall_index.size() != interior_walls.size()) {
            for (const Segment& wall : interior_walls) visit(wall);
            return;
        }
        wall_index.for_each_near(centre, reach, [&](int s) { visit(interior_walls[static_cast<std::size_t>(s)]); });
    }
};

}  // namespace troupe
