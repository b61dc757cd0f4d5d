// Small hand-built worlds for unit tests, so every expected value can be worked out by hand.
#pragma once

#include "world_def.hpp"

#include <string>

namespace troupe::test {

// A square arena with home x < 1 m, no pucks, no robots, exact sensors.
inline WorldDef bare_world(double side_m = 10.0) {
    WorldDef w;
    w.name = "bare";
    w.arena = {side_m, side_m};
    w.home = {0.0, 1.0, 0.0, side_m};
    w.time_limit_s = 1000.0;
    return w;
}

inline void add_robot(WorldDef& w, const std::string& name, double x, double y, double yaw_rad) {
    w.robots.push_back({name, {x, y, yaw_rad}});
}

inline void add_puck(WorldDef& w, double x, double y, Colour c) { w.pucks.push_back({x, y, c}); }

}  // namespace troupe::test
