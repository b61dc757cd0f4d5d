// The planar laser (SICK LMS200-like): ranges to walls and other robots.
//
// Pucks lie below the scan plane and are never seen (SPEC Reading). Walls are
// intersected analytically: the four arena walls as the inside of a box (two
// divisions per beam), interior walls as segments. Robots come from the grid:
// each nearby disc covers a small angular interval, and only the beams inside
// it are ray-cast against it, so the cost is O(beams + nearby robots).
// A model has at most one laser: it is robot_data_t's `laser`.
#pragma once

#include "devices/device.hpp"

#include <vector>

namespace troupe {

struct LaserDef {
    int samples = 181;            // beams across the field of view
    double fov_deg = 180.0;       // field of view, centred on the robot's heading, degrees
    double max_range_m = 8.0;     // maximum range, metres
    double noise_sd_m = 0.0;      // Gaussian range noise, standard deviation, metres (0 = exact)
    double offset_m = 0.0;        // laser origin ahead of the robot's centre (beyond the mount), metres
    DeviceMount mount;            // its pose on the body (robot models' `pose`)
};

struct LaserScan {
    double min_angle_rad = 0.0;
    double resolution_rad = 0.0;
    double max_range_m = 0.0;
    std::vector<float> ranges_m;  // first obstacle along each beam, or max_range_m
};

inline double reach_m(const LaserDef& laser) { return laser.max_range_m; }
std::vector<DeviceCone> cones_of(const LaserDef& laser);

// Fills out for the robot ctx.self (exact ranges when ctx.noise is null).
void sense(const LaserDef& laser, const SenseContext& ctx, LaserScan& out);

}  // namespace troupe
