// What one robot's devices measure at a step boundary, and what it commands.
// These are the simulation core's own types; the LCM adapter maps them to the
// wire messages of proto_lcm one to one. Each device's reading is defined in
// its own file (devices/); a model without a device reads it empty.
#pragma once

#include "colour.hpp"
#include "devices/device_set.hpp"
#include "geometry.hpp"

#include <cstdint>
#include <vector>

namespace troupe {

struct Position2dData {
    Pose2 odometry;  // relative to the start pose
    double vx_mps = 0.0, vy_mps = 0.0, va_radps = 0.0;
    bool stall = false;
};

struct RobotReadings {
    Position2dData position2d;
    LaserScan laser;              // empty: no laser
    BlobfinderData blobfinder;    // 0 x 0: no camera
    Pose2 gps;  // world frame
    GripperData gripper;          // PaddleState::None: no gripper
    DeviceReadings devices;       // the model's other devices (device_set.hpp), in its order per kind
};

struct RobotCommand {
    double forward_mps = 0.0;
    double turn_radps = 0.0;
    GripperAction gripper = GripperAction::None;
};

}  // namespace troupe
