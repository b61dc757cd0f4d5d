#include "devices/gripper.hpp"

#include <algorithm>
#include <cmath>

namespace troupe {

std::vector<DeviceCone> cones_of(const GripperDef& g, double body_radius_m) {
    // The zone as a thin sector from the body's edge: near enough to a rectangle to draw.
    const double half = std::atan2(g.width_m / 2, body_radius_m + g.reach_m);
    return {{0.0, 0.0, 0.0, 2 * half, body_radius_m, body_radius_m + g.reach_m}};
}

GripperModel::GripperModel(int paddle_steps, int lift_steps)
    : paddle_steps_(std::max(1, paddle_steps)), lift_steps_(std::max(1, lift_steps)) {}

GripperEvents GripperModel::step(GripperAction action) {
    GripperEvents events;
    const bool was_opening = paddle_dir_ < 0;
    switch (action) {
        case GripperAction::None: break;
        case GripperAction::Open: paddle_dir_ = paddle_pos_ > 0 ? -1 : 0; break;
        case GripperAction::Close: paddle_dir_ = paddle_pos_ < paddle_steps_ ? +1 : 0; break;
        case GripperAction::Lift: lift_dir_ = lift_pos_ < lift_steps_ ? +1 : 0; break;
        case GripperAction::Lower: lift_dir_ = lift_pos_ > 0 ? -1 : 0; break;
        case GripperAction::Stop: paddle_dir_ = 0; lift_dir_ = 0; break;
    }
    if (paddle_dir_ < 0 && !was_opening) events.opening_now = true;

    if (paddle_dir_ != 0) {
        paddle_pos_ = std::clamp(paddle_pos_ + paddle_dir_, 0, paddle_steps_);
        if (paddle_pos_ == paddle_steps_ && paddle_dir_ > 0) events.closed_now = true;
        if (paddle_pos_ == 0 || paddle_pos_ == paddle_steps_) paddle_dir_ = 0;
    }
    if (lift_dir_ != 0) {
        lift_pos_ = std::clamp(lift_pos_ + lift_dir_, 0, lift_steps_);
        if (lift_pos_ == 0 || lift_pos_ == lift_steps_) lift_dir_ = 0;
    }
    return events;
}

PaddleState GripperModel::paddles() const {
    if (paddle_pos_ == 0) return PaddleState::Open;
    if (paddle_pos_ == paddle_steps_) return PaddleState::Closed;
    return PaddleState::Moving;
}

LiftState GripperModel::lift() const {
    if (lift_pos_ == 0) return LiftState::Down;
    if (lift_pos_ == lift_steps_) return LiftState::Up;
    return LiftState::Moving;
}

}  // namespace troupe
