// Every tunable of the behaviours, with the study's values or the documented
// Readings as defaults, and the values of the algorithms' own keys
// (docs/CONTROLLERS.md). Loaded from a
// YAML parameter file; a missing key keeps its default, an unknown one is an error.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>

namespace troupe::client {

struct HomeRegion {
    double x_min_m = 0, x_max_m = 0, y_min_m = 0, y_max_m = 0;
    bool contains(double x, double y) const { return x >= x_min_m && x <= x_max_m && y >= y_min_m && y <= y_max_m; }
};

struct RandomWalkParams {
    double forward_mps = 0.3;        // Reading: cruising speed
    double turn_rate_max_dps = 20.0; // turn rate drawn uniformly in [-max, max], deg/s (Reading: per second)
    int redraw_steps = 20;           // a new turn rate every this many steps
};

// Which laser returns Obstacle Detected looks at (docs/CONTROLLERS.md, "The jam").
enum class ObstacleZone : std::uint8_t {
    Path,         // Reading: returns in the robot's way, in the strip its body sweeps driving forward
    FieldOfView,  // the literal "any laser range", over the whole 180 degrees (robots flanked on two sides freeze)
};

struct CollisionAvoidanceParams {
    double obstacle_range_m = 0.6;   // Obstacle Detected: a laser range under this...
    ObstacleZone obstacle_in = ObstacleZone::Path;  // ...among these returns
    double path_half_width_m = 0.20; // Path: returns closer than this to the line ahead (body radius 0.15 m + 5 cm)
    double turn_rate_min_dps = 20.0; // turn away at a rate drawn in [min, max], deg/s
    double turn_rate_max_dps = 40.0;
    int steps = 15;                  // how long the turn lasts
};

struct VisualServoParams {
    double detect_range_m = 1.2;     // Puck Detected: a puck blob within this range
    double forward_mps = 0.15;       // Reading: slower than cruising
    double gain_per_s = 1.5;         // turn rate = gain * bearing
    double max_turn_rate_dps = 60.0;
};

struct HomingParams {
    double forward_mps = 0.3;
    double gain_per_s = 1.5;         // turn rate = gain * heading error
    double max_turn_rate_dps = 60.0;
    double turn_in_place_deg = 80.0; // with a larger heading error, turn on the spot first
};

struct DropPuckParams {
    int back_off_steps = 10;         // Reading: after a drop, reverse this many steps...
    double back_off_mps = 0.2;
    int turn_away_steps = 12;        // ...then turn on the spot this many steps...
    double turn_away_dps = 90.0;     // ...at this rate (about 108 degrees in all)
};

// The values of the algorithms' own keys ("timer.alarm_steps.green"), set by
// a parameter file; a key not set reads as its default, which lives with the
// algorithm's key (algorithms/<name>.cpp), not here.
class AlgorithmSettings {
public:
    double get(std::string_view path, double default_value) const {
        const auto it = values_.find(path);
        return it == values_.end() ? default_value : it->second;
    }
    void set(std::string_view path, double value) { values_.insert_or_assign(std::string(path), value); }

private:
    std::map<std::string, double, std::less<>> values_;
};

struct ControllerParams {
    RandomWalkParams random_walk;
    CollisionAvoidanceParams collision_avoidance;
    VisualServoParams visual_servo;
    HomingParams homing;
    DropPuckParams drop_puck;
    AlgorithmSettings algorithm;     // the algorithms' own keys (their tables: algorithms/*.cpp)
    bool home_override = false;  // true when the file gives a home region (else the server's)
    HomeRegion home;
};

class ParamsFileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

ControllerParams load_params_file(const std::string& path);
ControllerParams load_params_text(const std::string& yaml_text, const std::string& name);

}  // namespace troupe::client
