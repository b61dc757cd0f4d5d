// One step's readings as a robot's controller sees them: the client-side
// device proxies (laser, blobfinder, GPS, gripper, position2d), decoded from
// the wire. Nothing here is ground truth beyond what those devices report.
// A model's listed devices (fiducial finders, ...) come as lists, in its order.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

// The wire type only by name: a controller that reads these proxies need not see the wire.
namespace troupe_lcm {
class robot_data_t;
}  // namespace troupe_lcm

namespace troupe::client {

// Puck colours by foraging order; blobs of any other colour are not pucks.
enum class PuckColour : std::uint8_t { Red = 0, Green = 1, Blue = 2 };
inline constexpr int kPuckColours = 3;
std::optional<PuckColour> puck_colour_of(std::int32_t rgb);
std::int32_t rgb_of(PuckColour c);
const char* name_of(PuckColour c);

struct LaserProxy {
    double min_angle_rad = 0, resolution_rad = 0, max_range_m = 0;
    std::vector<float> ranges_m;  // ranges_m[0] is the rightmost beam
    double bearing_of(std::size_t i) const { return min_angle_rad + resolution_rad * static_cast<double>(i); }
};

struct BlobProxy {
    PuckColour colour = PuckColour::Red;
    double range_m = 0, bearing_rad = 0;  // bearing: CCW (left) positive
    int area_px = 0, x_px = 0;
};

struct GpsProxy {
    double x_m = 0, y_m = 0, heading_rad = 0;
};

struct GripperProxy {
    bool paddles_open = true, paddles_closed = false;
    bool lift_down = true, lift_up = false;
    bool break_beam = false;
    int stored = 0;
};

// One ranger (Player's ranger: a sonar or IR ring, or a fan): a range per beam,
// each from its beam's origin on the body along its centre line.
struct RangerBeam {
    double x_m = 0, y_m = 0, yaw_rad = 0;  // the beam's origin on the body (x ahead, y left) and its heading, CCW positive
};
struct RangerProxy {
    double fov_rad = 0, min_range_m = 0, max_range_m = 0;
    std::vector<RangerBeam> beams;
    std::vector<float> ranges_m;  // one per beam; max_range_m: nothing seen
};

// One bumper (Player's bumper): contact switches on arcs of the body's edge.
struct BumperSegment {
    double start_rad = 0, end_rad = 0;  // the arc, CCW from the heading, start_rad < end_rad
    bool pressed = false;
    double bearing_rad() const { return (start_rad + end_rad) / 2; }
};
struct BumperProxy {
    std::vector<BumperSegment> segments;
};

// One target of a fiducial finder (Player's fiducial item), in the finder's frame.
struct FiducialItemProxy {
    int id = 0;                    // a beacon's id, or a robot's fiducial_id
    bool robot = false;            // false: a beacon
    double range_m = 0, bearing_rad = 0;  // bearing: CCW (left) positive
    double orientation_rad = 0;    // a robot's heading relative to the finder's; 0 for a beacon
};

struct FiducialProxy {
    double min_range_m = 0, max_range_m = 0, fov_rad = 0;
    std::vector<FiducialItemProxy> items;  // nearest first
};

struct Readings {
    std::int64_t step = 0;
    LaserProxy laser;
    std::vector<BlobProxy> blobs;  // pucks only, nearest first
    GpsProxy gps;
    GripperProxy gripper;
    double odometry_speed_mps = 0;
    bool stall = false;
    std::vector<RangerProxy> rangers;  // the model's rangers, in its order (none: a study robot)
    std::vector<BumperProxy> bumpers;  // the model's bumpers, in its order
    std::vector<FiducialProxy> fiducials;  // the model's fiducial finders, in its order
};

Readings readings_from(const troupe_lcm::robot_data_t& msg);

// What a controller commands, in the proxies' own terms (as libplayerc's
// position2d and gripper commands): the transport maps it to its wire.
enum class GripperCommand : std::uint8_t { None, Open, Close, Lift, Lower, Stop };

struct Command {
    double forward_mps = 0.0;  // position2d: forward speed
    double turn_radps = 0.0;   // position2d: turn rate, CCW positive
    GripperCommand gripper = GripperCommand::None;  // starts a motion; None lets the current one run
};

}  // namespace troupe::client
