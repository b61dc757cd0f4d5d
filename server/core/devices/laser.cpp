#include "devices/laser.hpp"

#include "scene_shapes.hpp"

#include <algorithm>
#include <cmath>

namespace troupe {

std::vector<DeviceCone> cones_of(const LaserDef& laser) {
    const double yaw = deg_to_rad(laser.mount.yaw_deg);
    const Vec2 apex = Vec2{laser.mount.x_m, laser.mount.y_m} + laser.offset_m * Vec2{std::cos(yaw), std::sin(yaw)};
    return {{apex.x(), apex.y(), yaw, deg_to_rad(laser.fov_deg), 0.0, laser.max_range_m}};
}

void sense(const LaserDef& laser, const SenseContext& ctx, LaserScan& out) {
    const SensorScene& scene = ctx.scene;
    const int self = ctx.self;
    const Pose2 pose = device_pose(ctx.body_pose, laser.mount);
    Stream* const noise = ctx.noise;
    const int n = std::max(1, laser.samples);
    const double fov = deg_to_rad(laser.fov_deg);
    out.min_angle_rad = n > 1 ? -fov / 2 : 0.0;
    out.resolution_rad = n > 1 ? fov / (n - 1) : 0.0;
    out.max_range_m = laser.max_range_m;
    out.ranges_m.resize(static_cast<std::size_t>(n));

    const Vec2 origin = pose.to_world({laser.offset_m, 0.0});
    const double first = pose.yaw_rad + out.min_angle_rad;

    // Beam directions by rotating the first one: one sin/cos pair per scan.
    thread_local std::vector<Vec2> dirs;
    thread_local std::vector<double> ranges;
    thread_local std::vector<const Segment*> walls;  // within reach of the origin (and some beyond)
    thread_local ShapesNear shapes;                  // obstacle circles and objects within reach
    dirs.resize(static_cast<std::size_t>(n));
    ranges.resize(static_cast<std::size_t>(n));
    walls.clear();
    scene.for_each_wall_near(origin, laser.max_range_m, [&](const Segment& wall) { walls.push_back(&wall); });
    gather_shapes_near(scene, origin, laser.max_range_m, shapes);
    const bool any_shape = !shapes.empty();

    // The running direction is kept in two scalars: as a Vec2 on the stack its two
    // halves were stored apart and loaded together, a store-forwarding stall each beam.
    // (Casting each beam in the same pass measured slower.)
    const double cr = std::cos(out.resolution_rad), sr = std::sin(out.resolution_rad);
    double dx = std::cos(first), dy = std::sin(first);
    for (int j = 0; j < n; ++j) {
        dirs[static_cast<std::size_t>(j)] = Vec2{dx, dy};
        const double nx = cr * dx - sr * dy, ny = sr * dx + cr * dy;
        dx = nx;
        dy = ny;
    }
    ray_box_inside_each(origin, dirs.data(), n, scene.arena_width_m, scene.arena_height_m, ranges.data());
    if (!walls.empty() || any_shape)
        for (int j = 0; j < n; ++j) {
            const auto k = static_cast<std::size_t>(j);
            const Vec2& dir = dirs[k];
            double r = ranges[k];
            for (const Segment* wall : walls) r = std::min(r, ray_segment(origin, dir, *wall));
            if (any_shape) r = std::min(r, ray_shapes(shapes, origin, dir));
            ranges[k] = r;
        }

    const double reach_any = laser.max_range_m + scene.max_robot_radius_m;
    scene.robot_grid.for_each_near(origin, reach_any, [&](int other) {
        if (other == self) return;
        const double radius = scene.robot_radii_m[static_cast<std::size_t>(other)];
        const double reach = laser.max_range_m + radius;
        const Vec2 centre = scene.robot_positions[static_cast<std::size_t>(other)];
        const Vec2 rel = centre - origin;
        const double dist = rel.norm();
        if (dist > reach) return;
        int lo = 0, hi = n - 1;
        if (dist > radius && n > 1) {
            const double half = std::asin(radius / dist);
            // Bearing measured from the first beam, wrapped about the heading so
            // the seam lies behind the robot, outside any field of view < 360 deg.
            const double mid = wrap_angle(std::atan2(rel.y(), rel.x()) - pose.yaw_rad) - out.min_angle_rad;
            const double a0 = mid - half, a1 = mid + half;
            if (a1 < 0.0 || a0 > fov) return;
            lo = std::max(0, static_cast<int>(std::floor(a0 / out.resolution_rad)));
            hi = std::min(n - 1, static_cast<int>(std::ceil(a1 / out.resolution_rad)));
        }
        for (int j = lo; j <= hi; ++j) {
            const auto k = static_cast<std::size_t>(j);
            ranges[k] = std::min(ranges[k], ray_disc(origin, dirs[k], centre, radius));
        }
    });

    for (int j = 0; j < n; ++j) {
        const auto k = static_cast<std::size_t>(j);
        double r = std::min(ranges[k], laser.max_range_m);
        if (noise != nullptr && laser.noise_sd_m > 0.0) r = std::clamp(r + noise->normal(laser.noise_sd_m), 0.0, laser.max_range_m);
        out.ranges_m[k] = static_cast<float>(r);
    }
}

}  // namespace troupe
