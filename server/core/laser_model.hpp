// The planar laser (SICK LMS200-like): ranges to walls and other robots.
//
// Pucks lie below the scan plane and are never seen (SPEC Reading). Walls are
// intersected analytically: the four arena walls as the inside of a box (two
// divisions per beam), interior walls as segments. Robots come from the grid:
// each nearby disc covers a small angular interval, and only the beams inside
// it are ray-cast against it, so the cost is O(beams + nearby robots).
#pragma once

#include "readings.hpp"
#include "rng.hpp"
#include "sensor_scene.hpp"
#include "world_def.hpp"

namespace troupe {

// Fills out for the robot self at pose; noise may be null (exact ranges).
void scan_laser(const LaserDef& laser, const SensorScene& scene, int self, const Pose2& pose,
                Stream* noise, LaserScan& out);

}  // namespace troupe
