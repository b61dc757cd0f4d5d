#include "world_keys.hpp"

#include "obstacle_sections.hpp"

#include <cmath>

namespace troupe {

namespace {

// The ranges are wide enough for any sensible world and narrow enough to catch
// a slip of units or of a digit: a 1e-9 s step or a 1e11 m arena would load
// and then run for days or exhaust memory.
#define TROUPE_KEY(path, unit, lo, hi, integer, field, meaning)                            \
    WorldKey {                                                                              \
        path, unit, lo, hi, integer, [](const WorldDef& w) { return static_cast<double>(w.field); }, \
            [](WorldDef& w, double v) { w.field = static_cast<std::remove_reference_t<decltype(w.field)>>(v); }, meaning \
    }

const WorldKey kKeys[] = {
    TROUPE_KEY("time_step_s", "s", 0.001, 1.0, false, time_step_s, "simulated time per step (SPEC section 2)"),
    TROUPE_KEY("time_limit_s", "s", 0.1, 1e7, false, time_limit_s,
               "the safety net: a trial runs until every puck is home; one still running here ends as `truncated`"),
    TROUPE_KEY("physics_substeps", "", 1, 100, true, physics_substeps, "Box2D steps per simulation step"),
    TROUPE_KEY("arena.width_m", "m", 0.5, 1000.0, false, arena.width_m, "inner width; four walls enclose the arena (required)"),
    TROUPE_KEY("arena.height_m", "m", 0.5, 1000.0, false, arena.height_m, "inner height (required)"),
    TROUPE_KEY("pucks.radius_m", "m", 0.005, 1.0, false, puck_model.radius_m, "puck radius"),
    TROUPE_KEY("pucks.height_m", "m", 0.001, 1.0, false, puck_model.height_m, "its apparent height in the camera"),
    TROUPE_KEY("pucks.mass_kg", "kg", 0.001, 100.0, false, puck_model.mass_kg, "puck mass"),
    TROUPE_KEY("pucks.floor_damping_per_s", "1/s", 0.0, 100.0, false, puck_model.floor_damping_per_s,
               "linear damping standing for floor friction: a pushed puck slides, then stops"),
    TROUPE_KEY("robot.radius_m", "m", 0.02, 5.0, false, robot_model.radius_m, "body disc (Pioneer 2DX, about 0.30 m across)"),
    TROUPE_KEY("robot.mass_kg", "kg", 0.1, 1000.0, false, robot_model.mass_kg, "body mass"),
    TROUPE_KEY("robot.max_speed_mps", "m/s", 0.01, 10.0, false, robot_model.max_speed_mps, "forward speed limit (commands are clamped)"),
    TROUPE_KEY("robot.max_turn_rate_dps", "deg/s", 1.0, 3600.0, false, robot_model.max_turn_rate_dps, "turn-rate limit"),
    TROUPE_KEY("robot.stall_ratio", "", 0.0, 1.0, false, robot_model.stall_ratio,
               "position2d reports a stall when measured speed < ratio × commanded"),
    TROUPE_KEY("laser.samples", "", 1, 4096, true, laser.samples, "beams over the field of view (181: 1° apart)"),
    TROUPE_KEY("laser.fov_deg", "deg", 1.0, 359.0, false, laser.fov_deg, "field of view, centred on the heading"),
    TROUPE_KEY("laser.max_range_m", "m", 0.1, 100.0, false, laser.max_range_m, "maximum range (SICK LMS200-like)"),
    TROUPE_KEY("laser.noise_sd_m", "m", 0.0, 1.0, false, laser.noise_sd_m, "Gaussian range noise, from the robot's own seeded stream"),
    TROUPE_KEY("laser.offset_m", "m", 0.0, 5.0, false, laser.offset_m, "laser origin ahead of the body centre"),
    TROUPE_KEY("camera.fov_deg", "deg", 1.0, 179.0, false, camera.fov_deg, "horizontal field of view"),
    TROUPE_KEY("camera.max_range_m", "m", 0.05, 100.0, false, camera.max_range_m, "pucks farther away are not reported"),
    TROUPE_KEY("camera.image_width_px", "px", 1, 8192, true, camera.image_width_px, "image width, for blob coordinates"),
    TROUPE_KEY("camera.image_height_px", "px", 1, 8192, true, camera.image_height_px, "image height"),
    TROUPE_KEY("camera.height_m", "m", 0.001, 10.0, false, camera.height_m, "camera height, for blob rows"),
    TROUPE_KEY("camera.range_noise_sd_m", "m", 0.0, 1.0, false, camera.range_noise_sd_m, "Gaussian noise on a blob's range"),
    TROUPE_KEY("gripper.paddle_time_s", "s", 0.001, 60.0, false, gripper.paddle_time_s, "to open or close the paddles (0.3 s: 3 steps)"),
    TROUPE_KEY("gripper.lift_time_s", "s", 0.001, 60.0, false, gripper.lift_time_s, "to raise or lower the lift"),
    TROUPE_KEY("gripper.reach_m", "m", 0.001, 2.0, false, gripper.reach_m, "break-beam zone depth ahead of the body"),
    TROUPE_KEY("gripper.width_m", "m", 0.001, 2.0, false, gripper.width_m, "break-beam zone width (the paddle gap)"),
};

#undef TROUPE_KEY

}  // namespace

std::span<const WorldKey> world_number_keys() { return kKeys; }

const WorldKey* find_world_key(std::string_view path) { return find_key(world_number_keys(), path); }

std::string world_keys_markdown() {
    WorldDef defaults;
    defaults.arena = {std::nan(""), std::nan("")};  // required: no default
    return markdown_rows<WorldDef>(kKeys, defaults) + markdown_rows<ObjectKindDef>(object_kind_keys(), ObjectKindDef{});
}

}  // namespace troupe
