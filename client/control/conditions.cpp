#include "conditions.hpp"

#include <cmath>

namespace troupe::client {

namespace {

// Reading (docs/CONTROLLERS.md, "The jam"): a return is in the robot's way
// when it lies in the strip its body sweeps driving forward: ahead of its
// centre and nearer than half_width_m to the line along its heading. A wall
// or a robot beside it is not, so a robot flanked on two sides can still turn
// to a free heading and leave, which turning in place never gives it when
// every return of the 180-degree scan counts.
bool in_path(double range_m, double bearing_rad, double half_width_m) {
    const double ahead_m = range_m * std::cos(bearing_rad);
    return ahead_m > 1e-9 && std::abs(range_m * std::sin(bearing_rad)) < half_width_m;
}

// A ranger or bumper counts only ahead (its bearing in the front half, as
// the study's 180-degree laser): a robot turning in place cannot clear a
// touch or a return behind it, and driving on leaves it.
constexpr double kAheadRad = 3.14159265358979323846 / 2;

}  // namespace

Conditions sense_conditions(const Readings& r, const ControllerParams& p, const HomeRegion& home) {
    Conditions c;
    const CollisionAvoidanceParams& a = p.collision_avoidance;
    const bool whole_scan = a.obstacle_in == ObstacleZone::FieldOfView;
    float nearest = static_cast<float>(a.obstacle_range_m);
    for (std::size_t i = 0; i < r.laser.ranges_m.size(); ++i) {
        const float range = r.laser.ranges_m[i];
        if (range >= nearest) continue;  // most beams: far, and no trigonometry
        const double bearing = r.laser.bearing_of(i);
        if (!whole_scan && !in_path(range, bearing, a.path_half_width_m)) continue;
        nearest = range;
        c.obstacle = true;
        c.obstacle_side = bearing >= 0.0 ? +1 : -1;
    }
    // A robot without a laser (docs/CONTROLLERS.md, "Rangers and bumpers"):
    // a ranger beam that sees something, by the laser's rule applied to where
    // the beam's return lies on the body, and a pressed bumper ahead, which
    // is nearer than any return. A study robot has neither: its loop is the laser's alone.
    for (const RangerProxy& g : r.rangers)
        for (std::size_t i = 0; i < g.ranges_m.size(); ++i) {
            const float range = g.ranges_m[i];
            if (range >= nearest || range >= g.max_range_m) continue;
            const RangerBeam& b = g.beams[i];
            if (std::abs(std::remainder(b.yaw_rad, 2 * 3.14159265358979323846)) >= kAheadRad) continue;
            const double x = b.x_m + range * std::cos(b.yaw_rad), y = b.y_m + range * std::sin(b.yaw_rad);
            if (!whole_scan && !in_path(std::hypot(x, y), std::atan2(y, x), a.path_half_width_m)) continue;
            nearest = range;
            c.obstacle = true;
            c.obstacle_side = y >= 0.0 ? +1 : -1;
        }
    // A puck between the paddles is what the robot came for, not an obstacle.
    if (!r.gripper.break_beam) {
        double nearest_bearing = kAheadRad;
        for (const BumperProxy& g : r.bumpers)
            for (const BumperSegment& s : g.segments) {
                const double bearing = std::remainder(s.bearing_rad(), 2 * 3.14159265358979323846);
                if (!s.pressed || std::abs(bearing) >= nearest_bearing) continue;
                nearest_bearing = std::abs(bearing);
                c.obstacle = true;
                c.obstacle_side = bearing >= 0.0 ? +1 : -1;
            }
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
