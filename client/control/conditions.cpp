#include "conditions.hpp"

namespace troupe::client {

Conditions sense_conditions(const Readings& r, const ControllerParams& p, const HomeRegion& home) {
    Conditions c;
    float nearest = static_cast<float>(p.collision_avoidance.obstacle_range_m);
    for (std::size_t i = 0; i < r.laser.ranges_m.size(); ++i)
        if (r.laser.ranges_m[i] < nearest) {
            nearest = r.laser.ranges_m[i];
            c.obstacle = true;
            c.obstacle_side = r.laser.bearing_of(i) >= 0.0 ? +1 : -1;
        }
    for (const BlobProxy& b : r.blobs)  // nearest first
        if (b.range_m <= p.visual_servo.detect_range_m) {
            c.puck = true;
            c.det = b.colour;
            c.puck_bearing_rad = b.bearing_rad;
            break;
        }
    c.grasping = r.gripper.paddles_closed && r.gripper.lift_up;
    c.break_beam = r.gripper.break_beam;
    c.inside_home = home.contains(r.gps.x_m, r.gps.y_m);
    c.gripper_idle = r.gripper.paddles_open && r.gripper.lift_down;
    return c;
}

}  // namespace troupe::client
