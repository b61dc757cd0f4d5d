// What every device model shares: where it sits on the body, what it sees
// the world through, and the shape the viewer draws for it.
//
// A device model is a file of its own in this folder: a definition struct
// (defaults, units), its key rows (NumberKey), a sense function over the
// read-only SensorScene, an actuate where it has one, how far it reaches (the
// scene's grids are sized from the largest reach of any model's devices) and
// its cones for the viewer. device_set.hpp is the one table that lists them.
#pragma once

#include "geometry.hpp"
#include "rng.hpp"
#include "sensor_scene.hpp"

#include <vector>

namespace troupe {

// A device's pose on the robot's body: x ahead of the centre, y to the left,
// yaw counter-clockwise from the heading.
struct DeviceMount {
    double x_m = 0.0;
    double y_m = 0.0;
    double yaw_deg = 0.0;

    bool is_body_centre() const { return x_m == 0.0 && y_m == 0.0 && yaw_deg == 0.0; }
};

// The device's pose in the world for a body at body_pose. A device at the
// body's centre gets body_pose itself, bit for bit.
inline Pose2 device_pose(const Pose2& body_pose, const DeviceMount& mount) {
    if (mount.is_body_centre()) return body_pose;
    const Vec2 at = body_pose.to_world({mount.x_m, mount.y_m});
    return {at.x(), at.y(), wrap_angle(body_pose.yaw_rad + deg_to_rad(mount.yaw_deg))};
}

// What a device covers, in the robot's frame, for drawing: a sector from
// apex (x, y) centred on yaw, fov wide, from min to max range. A laser is
// one cone, a sonar ring one per transducer, a bumper one per segment.
struct DeviceCone {
    double x_m = 0.0, y_m = 0.0;
    double yaw_rad = 0.0;
    double fov_rad = 0.0;
    double min_range_m = 0.0, max_range_m = 0.0;
};

// Everything a device's sense function may look at for one robot.
struct SenseContext {
    const SensorScene& scene;
    int self;               // the robot's index (it does not see itself)
    Pose2 body_pose;        // the robot's pose, world frame
    double body_radius_m;   // the robot's disc
    Stream* noise;          // this device's own seeded stream; null without noise
};

}  // namespace troupe
