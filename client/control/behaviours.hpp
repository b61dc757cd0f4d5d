// The six behaviours of SPEC section 3. Exactly one is active each step.
//
// Random Walk, Visual Servo and Homing act one step at a time. Collision
// Avoidance (a timed turn), Grasp Puck (close, then lift) and Drop Puck (lower,
// open, back off, turn away) run to their end once started: while one is
// running, the behaviour network is not consulted (SPEC: a multi-step
// behaviour runs to its end). Each draws its randomness from the robot's stream.
#pragma once

#include "conditions.hpp"
#include "params.hpp"
#include "device_proxies.hpp"
#include "rng.hpp"

#include <cstdint>
#include <string_view>

namespace troupe::client {

enum class Behaviour : std::uint8_t { RandomWalk, CollisionAvoidance, VisualServo, GraspPuck, Homing, DropPuck };
std::string_view name_of(Behaviour b);

class Behaviours {
public:
    Behaviours(const ControllerParams& params, const HomeRegion& home, Stream& random);

    // Called when b becomes active (it was not active the step before).
    void start(Behaviour b, const Conditions& c);
    Command run(Behaviour b, const Readings& r, const Conditions& c);
    // True while a run-to-completion behaviour started earlier has not finished.
    bool busy() const { return busy_; }

    double random_walk_rate_dps() const { return walk_rate_dps_; }

private:
    Command random_walk();
    Command collision_avoidance();
    Command visual_servo(const Conditions& c) const;
    Command grasp_puck(const Readings& r);
    Command homing(const Readings& r) const;
    Command drop_puck(const Readings& r);

    const ControllerParams& p_;
    Stream& random_;
    bool busy_ = false;
    double walk_rate_dps_ = 0.0;
    int walk_steps_ = 0;          // steps since the turn rate was drawn
    int avoid_left_ = 0;          // steps of avoidance still to turn
    double avoid_rate_dps_ = 0.0; // signed
    int phase_ = 0, phase_steps_ = 0, total_steps_ = 0;
    const HomeRegion& home_;  // the controller's: with several homes it changes to the nearest
};

}  // namespace troupe::client
