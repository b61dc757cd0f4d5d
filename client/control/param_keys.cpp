#include "param_keys.hpp"

#include "algorithms.hpp"

#include <iterator>
#include <vector>

#include <type_traits>

namespace troupe::client {

namespace {

#define TROUPE_PARAM(path, unit, lo, hi, integer, field, meaning)                                          \
    ParamKey {                                                                                              \
        path, unit, lo, hi, integer, [](const ControllerParams& p) { return static_cast<double>(p.field); }, \
            [](ControllerParams& p, double v) { p.field = static_cast<std::remove_reference_t<decltype(p.field)>>(v); }, meaning     \
    }

const ParamKey kKeys[] = {
    TROUPE_PARAM("random_walk.forward_mps", "m/s", 0.0, 2.0, false, random_walk.forward_mps, "cruising speed (Reading)"),
    TROUPE_PARAM("random_walk.turn_rate_max_dps", "deg/s", 0.0, 360.0, false, random_walk.turn_rate_max_dps,
                 "turn rate drawn uniformly from ± this (SPEC: 20; Reading: per second)"),
    TROUPE_PARAM("random_walk.redraw_steps", "steps", 1, 10000, true, random_walk.redraw_steps, "a new turn rate every this many steps"),
    TROUPE_PARAM("collision_avoidance.obstacle_range_m", "m", 0.05, 10.0, false, collision_avoidance.obstacle_range_m,
                 "Obstacle Detected: a laser return nearer than this (SPEC: 0.6)"),
    TROUPE_PARAM("collision_avoidance.path_half_width_m", "m", 0.01, 5.0, false, collision_avoidance.path_half_width_m,
                 "obstacle_in: path: returns within this of the line ahead count (Reading: body radius + 5 cm)"),
    TROUPE_PARAM("collision_avoidance.turn_rate_min_dps", "deg/s", 0.0, 360.0, false, collision_avoidance.turn_rate_min_dps,
                 "the avoidance turn's rate is drawn from [min, max] (SPEC: 20 to 40)"),
    TROUPE_PARAM("collision_avoidance.turn_rate_max_dps", "deg/s", 0.0, 360.0, false, collision_avoidance.turn_rate_max_dps, ""),
    TROUPE_PARAM("collision_avoidance.steps", "steps", 1, 10000, true, collision_avoidance.steps, "how long the turn lasts (SPEC: 15)"),
    TROUPE_PARAM("visual_servo.detect_range_m", "m", 0.05, 10.0, false, visual_servo.detect_range_m,
                 "Puck Detected: a puck blob within this range (SPEC: about 1.2)"),
    TROUPE_PARAM("visual_servo.forward_mps", "m/s", 0.0, 2.0, false, visual_servo.forward_mps, "speed toward the puck (Reading: slower than cruising)"),
    TROUPE_PARAM("visual_servo.gain_per_s", "1/s", 0.01, 100.0, false, visual_servo.gain_per_s, "turn rate = gain × the puck's bearing"),
    TROUPE_PARAM("visual_servo.max_turn_rate_dps", "deg/s", 1.0, 3600.0, false, visual_servo.max_turn_rate_dps, "its limit"),
    TROUPE_PARAM("homing.forward_mps", "m/s", 0.0, 2.0, false, homing.forward_mps, "speed home (Reading)"),
    TROUPE_PARAM("homing.gain_per_s", "1/s", 0.01, 100.0, false, homing.gain_per_s, "turn rate = gain × heading error"),
    TROUPE_PARAM("homing.max_turn_rate_dps", "deg/s", 1.0, 3600.0, false, homing.max_turn_rate_dps, "its limit"),
    TROUPE_PARAM("homing.turn_in_place_deg", "deg", 1.0, 180.0, false, homing.turn_in_place_deg,
                 "with a larger heading error, turn on the spot first"),
    TROUPE_PARAM("drop_puck.back_off_steps", "steps", 0, 1000, true, drop_puck.back_off_steps, "after a drop, reverse this many steps... (Reading)"),
    TROUPE_PARAM("drop_puck.back_off_mps", "m/s", 0.0, 2.0, false, drop_puck.back_off_mps, "...at this speed..."),
    TROUPE_PARAM("drop_puck.turn_away_steps", "steps", 0, 1000, true, drop_puck.turn_away_steps, "...then turn on the spot this many steps..."),
    TROUPE_PARAM("drop_puck.turn_away_dps", "deg/s", 0.0, 3600.0, false, drop_puck.turn_away_dps, "...at this rate"),
};

#undef TROUPE_PARAM

}  // namespace

std::span<const ParamKey> param_keys() {
    // The behaviours' keys, then each algorithm's, in the table's order.
    static const std::vector<ParamKey> all = [] {
        std::vector<ParamKey> v(std::begin(kKeys), std::end(kKeys));
        for (const AlgorithmDef* a : algorithm_table()) v.insert(v.end(), a->keys.begin(), a->keys.end());
        return v;
    }();
    return all;
}

std::span<const ParamKey> behaviour_param_keys() { return kKeys; }

const ParamKey* find_param_key(std::string_view path) { return find_key<ControllerParams>(param_keys(), path); }

std::string param_keys_markdown() { return markdown_rows<ControllerParams>(param_keys(), ControllerParams{}); }

}  // namespace troupe::client
