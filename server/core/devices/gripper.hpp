// The two-degree-of-freedom gripper as a timed state machine.
//
// Paddles and lift each move between two end states; a motion takes a fixed
// number of steps (SPEC Reading: not zero). A motion started in the opposite
// direction mid-way reverses from where it is. STOP freezes both motions where
// they are (they read as moving). Which puck is held is the Simulation's
// business; this model only says when the paddles have just closed or begun to open.
//
// The break-beam zone is a rectangle ahead of the body: from the body's edge,
// reach_m deep and width_m wide. A model has at most one gripper, at its front:
// it is robot_data_t's `gripper`; a robot without one reads PaddleState::None.
#pragma once

#include "devices/device.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

namespace troupe {

struct GripperDef {
    double paddle_time_s = 0.3;   // time to open or to close the paddles, seconds
    double lift_time_s = 0.3;     // time to raise or to lower the lift, seconds
    double reach_m = 0.12;        // break-beam zone depth ahead of the body, metres
    double width_m = 0.14;        // gap between open paddles (break-beam zone width), metres
};

enum class PaddleState : std::uint8_t { None = 0, Open = 1, Closed = 2, Moving = 3 };  // None: no gripper
enum class LiftState : std::uint8_t { None = 0, Down = 1, Up = 2, Moving = 3 };
enum class GripperAction : std::uint8_t { None = 0, Open = 1, Close = 2, Lift = 3, Lower = 4, Stop = 5 };

struct GripperData {
    PaddleState paddles = PaddleState::Open;
    LiftState lift = LiftState::Down;
    bool break_beam = false;
    int stored = 0;
};

inline double reach_m(const GripperDef& g, double body_radius_m) { return body_radius_m + g.reach_m; }
std::vector<DeviceCone> cones_of(const GripperDef& g, double body_radius_m);

// Whether the point p (world frame) lies in the break-beam zone of a body at pose.
inline bool in_beam_zone(const GripperDef& g, double body_radius_m, const Pose2& pose, const Vec2& p) {
    const Vec2 local = pose.to_local(p);
    return local.x() >= body_radius_m && local.x() <= body_radius_m + g.reach_m && std::abs(local.y()) <= g.width_m / 2;
}
// The zone's centre, and a radius around it that holds the whole zone (for grid queries).
inline Vec2 beam_zone_centre(const GripperDef& g, double body_radius_m, const Pose2& pose) {
    return pose.to_world({body_radius_m + g.reach_m / 2, 0.0});
}
inline double beam_zone_query_m(const GripperDef& g) { return g.reach_m + g.width_m; }
// Where a held puck of puck_radius_m sits: just ahead of the body.
inline Vec2 carry_point(double body_radius_m, double puck_radius_m, const Pose2& pose) {
    return pose.to_world({body_radius_m + puck_radius_m + 0.005, 0.0});
}

struct GripperEvents {
    bool closed_now = false;   // the paddles finished closing during this step
    bool opening_now = false;  // the paddles began opening during this step
};

class GripperModel {
public:
    GripperModel(int paddle_steps, int lift_steps);

    // Applies a command at the start of a step, then advances one step.
    GripperEvents step(GripperAction action);

    PaddleState paddles() const;
    LiftState lift() const;
    bool closed_and_raised() const { return paddle_pos_ == paddle_steps_ && lift_pos_ == lift_steps_; }

private:
    // Positions count steps from open / down (0) to closed / up (full).
    int paddle_steps_, lift_steps_;
    int paddle_pos_ = 0, lift_pos_ = 0;
    int paddle_dir_ = 0, lift_dir_ = 0;  // -1, 0, +1
};

}  // namespace troupe
