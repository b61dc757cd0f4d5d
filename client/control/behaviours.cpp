#include "behaviours.hpp"

#include <algorithm>
#include <cmath>

namespace troupe::client {

namespace {
constexpr double kPi = 3.14159265358979323846;
double rad(double deg) { return deg * kPi / 180.0; }
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }
double clamp_abs(double v, double limit) { return std::clamp(v, -limit, limit); }
using G = GripperCommand;
// A gripper motion that has not finished after this many steps is given up
// (the gripper was stopped or is broken); the network decides again.
constexpr int kGripperGiveUpSteps = 50;
}  // namespace

std::string_view name_of(Behaviour b) {
    switch (b) {
        case Behaviour::RandomWalk: return "random_walk";
        case Behaviour::CollisionAvoidance: return "collision_avoidance";
        case Behaviour::VisualServo: return "visual_servo";
        case Behaviour::GraspPuck: return "grasp_puck";
        case Behaviour::Homing: return "homing";
        case Behaviour::DropPuck: return "drop_puck";
    }
    return "?";
}

Behaviours::Behaviours(const ControllerParams& params, const HomeRegion& home, Stream& random)
    : p_(params), random_(random), walk_steps_(params.random_walk.redraw_steps), home_(home) {}

void Behaviours::start(Behaviour b, const Conditions& c) {
    phase_ = 0;
    phase_steps_ = 0;
    total_steps_ = 0;
    switch (b) {
        case Behaviour::CollisionAvoidance: {
            const auto& a = p_.collision_avoidance;
            avoid_left_ = a.steps;
            const double rate = random_.uniform(a.turn_rate_min_dps, a.turn_rate_max_dps);
            // Turn away from the side of the nearest obstacle (right when it is
            // dead ahead or left); with no laser obstacle, from the puck's side.
            const int side = c.obstacle ? c.obstacle_side : (c.puck_bearing_rad >= 0.0 ? +1 : -1);
            avoid_rate_dps_ = side >= 0 ? -rate : rate;
            busy_ = true;
            break;
        }
        case Behaviour::GraspPuck:
        case Behaviour::DropPuck: busy_ = true; break;
        default: busy_ = false; break;
    }
}

Command Behaviours::run(Behaviour b, const Readings& r, const Conditions& c) {
    switch (b) {
        case Behaviour::RandomWalk: return random_walk();
        case Behaviour::CollisionAvoidance: return collision_avoidance();
        case Behaviour::VisualServo: return visual_servo(c);
        case Behaviour::GraspPuck: return grasp_puck(r);
        case Behaviour::Homing: return homing(r);
        case Behaviour::DropPuck: return drop_puck(r);
    }
    return {};
}

Command Behaviours::random_walk() {
    const auto& w = p_.random_walk;
    if (walk_steps_ >= w.redraw_steps) {
        walk_rate_dps_ = random_.uniform(-w.turn_rate_max_dps, w.turn_rate_max_dps);
        walk_steps_ = 0;
    }
    ++walk_steps_;
    return {w.forward_mps, rad(walk_rate_dps_), G::None};
}

Command Behaviours::collision_avoidance() {
    if (--avoid_left_ <= 0) busy_ = false;
    return {0.0, rad(avoid_rate_dps_), G::None};
}

Command Behaviours::visual_servo(const Conditions& c) const {
    const auto& v = p_.visual_servo;
    return {v.forward_mps, clamp_abs(v.gain_per_s * c.puck_bearing_rad, rad(v.max_turn_rate_dps)), G::None};
}

Command Behaviours::grasp_puck(const Readings& r) {
    // Stop, close the paddles, raise the lift. Done when closed and raised, or
    // when the paddles closed on nothing (the puck slipped away).
    Command cmd;
    const auto& g = r.gripper;
    if (++total_steps_ > kGripperGiveUpSteps) { busy_ = false; return cmd; }
    if (!g.paddles_closed) cmd.gripper = G::Close;
    else if (!g.break_beam) busy_ = false;
    else if (!g.lift_up) cmd.gripper = G::Lift;
    else busy_ = false;
    return cmd;
}

Command Behaviours::homing(const Readings& r) const {
    const auto& h = p_.homing;
    // Aim at the middle of the home strip, level with the robot (clamped into the region).
    const double tx = (home_.x_min_m + home_.x_max_m) / 2;
    const double margin = std::min(0.5, (home_.y_max_m - home_.y_min_m) / 2);
    const double ty = std::clamp(r.gps.y_m, home_.y_min_m + margin, home_.y_max_m - margin);
    const double err = wrap(std::atan2(ty - r.gps.y_m, tx - r.gps.x_m) - r.gps.heading_rad);
    Command cmd;
    cmd.turn_radps = clamp_abs(h.gain_per_s * err, rad(h.max_turn_rate_dps));
    // Drive while turning (slower the farther off course), so that a robot
    // turned aside by collision avoidance moves around the obstacle instead
    // of turning straight back into it.
    cmd.forward_mps = std::abs(err) < rad(h.turn_in_place_deg) ? h.forward_mps * std::cos(err) : 0.0;
    return cmd;
}

Command Behaviours::drop_puck(const Readings& r) {
    // Phases: 0 lower the lift, 1 open the paddles, 2 back off, 3 turn away.
    const auto& d = p_.drop_puck;
    Command cmd;
    if (phase_ <= 1 && ++total_steps_ > kGripperGiveUpSteps) { busy_ = false; return cmd; }
    if (phase_ == 0) {
        if (!r.gripper.lift_down) { cmd.gripper = G::Lower; return cmd; }
        phase_ = 1;
    }
    if (phase_ == 1) {
        if (!r.gripper.paddles_open) { cmd.gripper = G::Open; return cmd; }
        phase_ = 2;
        phase_steps_ = 0;
    }
    if (phase_ == 2) {
        if (phase_steps_ < d.back_off_steps) { ++phase_steps_; cmd.forward_mps = -d.back_off_mps; return cmd; }
        phase_ = 3;
        phase_steps_ = 0;
    }
    if (phase_steps_ < d.turn_away_steps) {
        ++phase_steps_;
        cmd.turn_radps = rad(d.turn_away_dps);
        if (phase_steps_ == d.turn_away_steps) busy_ = false;
        return cmd;
    }
    busy_ = false;
    return cmd;
}

}  // namespace troupe::client
