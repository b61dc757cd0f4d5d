// What one robot's devices measure at a step boundary, and what it commands.
// These are the simulation core's own types; the LCM adapter maps them to the
// wire messages of proto_lcm one to one.
#pragma once

#include "colour.hpp"
#include "geometry.hpp"

#include <cstdint>
#include <vector>

namespace troupe {

struct LaserScan {
    double min_angle_rad = 0.0;
    double resolution_rad = 0.0;
    double max_range_m = 0.0;
    std::vector<float> ranges_m;  // first obstacle along each beam, or max_range_m
};

struct Blob {
    Colour colour = Colour::Red;
    int area_px = 0;
    int x_px = 0, y_px = 0;                           // centroid
    int left_px = 0, right_px = 0, top_px = 0, bottom_px = 0;  // bounding box, inclusive
    double range_m = 0.0;
    double bearing_rad = 0.0;  // robot frame, CCW (left) positive
};

struct BlobfinderData {
    int width_px = 0, height_px = 0;
    std::vector<Blob> blobs;  // nearest first
};

struct Position2dData {
    Pose2 odometry;  // relative to the start pose
    double vx_mps = 0.0, vy_mps = 0.0, va_radps = 0.0;
    bool stall = false;
};

enum class PaddleState : std::uint8_t { Open = 1, Closed = 2, Moving = 3 };
enum class LiftState : std::uint8_t { Down = 1, Up = 2, Moving = 3 };

struct GripperData {
    PaddleState paddles = PaddleState::Open;
    LiftState lift = LiftState::Down;
    bool break_beam = false;
    int stored = 0;
};

struct RobotReadings {
    Position2dData position2d;
    LaserScan laser;
    BlobfinderData blobfinder;
    Pose2 gps;  // world frame
    GripperData gripper;
};

enum class GripperAction : std::uint8_t { None = 0, Open = 1, Close = 2, Lift = 3, Lower = 4, Stop = 5 };

struct RobotCommand {
    double forward_mps = 0.0;
    double turn_radps = 0.0;
    GripperAction gripper = GripperAction::None;
};

}  // namespace troupe
