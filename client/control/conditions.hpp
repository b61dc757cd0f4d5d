// The activation conditions of SPEC section 4, computed each step from the
// robot's own readings only.
#pragma once

#include "params.hpp"
#include "device_proxies.hpp"

#include <optional>

namespace troupe::client {

struct Conditions {
    bool obstacle = false;           // Obstacle Detected: a laser or ranger return under obstacle_range_m, in the robot's path (Reading), or a bumper pressed ahead
    int obstacle_side = 0;           // side of the nearest such return: +1 left, -1 right (0: none)
    bool puck = false;               // Puck Detected: a puck blob within detect_range_m
    std::optional<PuckColour> det;   // Det: colour of the nearest such puck
    double puck_bearing_rad = 0.0;   // its bearing, CCW (left) positive
    bool grasping = false;           // Grasping Puck: paddles closed and lift up
    bool break_beam = false;         // Break-Beam On
    bool inside_home = false;        // Inside Home: the GPS position lies in the home region
    bool gripper_idle = true;        // paddles open and lift down (troupe's column for uncovered cases)
};

Conditions sense_conditions(const Readings& r, const ControllerParams& p, const HomeRegion& home);

}  // namespace troupe::client
