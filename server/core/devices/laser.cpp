#include "devices/laser.hpp"

#include "scene_shapes.hpp"

#include <algorithm>
#include <cmath>

namespace troupe {

namespace {

// The beams [lo, hi] of a scan that can meet a robot's disc, seen at rel from the laser's
// origin (dist its length, beyond the disc's radius), or false when the disc is out of view.
struct BeamWindow {
    double yaw_rad, min_angle_rad, fov_rad, resolution_rad;
    int beams;
    bool rough;  // the rough bounds hold: a view of at most half a turn, a heading within [-pi, pi]

    // From the bearings a0 and a1 of the disc's edges, measured from the first beam.
    bool between(double a0, double a1, int& lo, int& hi) const {
        if (a1 < 0.0 || a0 > fov_rad) return false;
        lo = std::max(0, static_cast<int>(std::floor(a0 / resolution_rad)));
        hi = std::min(beams - 1, static_cast<int>(std::ceil(a1 / resolution_rad)));
        return true;
    }

    // The bearing is wrapped about the heading, so that the seam lies behind the
    // robot. A view wider than half a turn can meet a disc on both sides of the seam:
    // then every beam is cast (those beyond the disc's edges miss it), also where the
    // disc only grazes the far side to within rounding (kGraze).
    bool exact(const Vec2& rel, double dist, double radius, int& lo, int& hi) const {
        constexpr double kGraze = 1e-9;
        const double half = std::asin(radius / dist);
        const double mid = wrap_angle(std::atan2(rel.y(), rel.x()) - yaw_rad) - min_angle_rad;
        const double a0 = mid - half, a1 = mid + half;
        if (fov_rad > kPi && (a0 + 2.0 * kPi <= fov_rad + kGraze || a1 - 2.0 * kPi >= -kGraze)) {
            lo = 0;
            hi = beams - 1;
            return true;
        }
        return between(a0, a1, lo, hi);
    }

    // The exact window's beams, and perhaps a few more, without atan2 and asin: the
    // bearing from rough_bearing, the half-width from asin(x) <= x + x^3/5 (x <= 1/2),
    // both widened by kPad. Every beam the exact window leaves out lies a whole
    // resolution outside the disc's edge and misses it, so the ranges are the same
    // doubles. Where the disc is so near either end of the view that the exact test
    // might rule it out of view where this one does not, the exact one decides. The
    // fields of view over half a turn and discs nearer than two radii take the exact
    // path: there the seam, or a wide half-width, could put the two on different sides
    // (and so does a heading outside [-pi, pi], which rough_wrap_angle does not wrap).
    bool covering(const Vec2& rel, double dist, double radius, int& lo, int& hi) const {
        constexpr double kPad = 1e-4;     // > kRoughBearingErrorRad and the rounding of either path
        constexpr double kUnsure = 2e-3;  // > the widest excess: kPad + that error + asin's bound (1.5e-3 at 1/2)
        const double x = radius / dist;
        if (!rough || x > 0.5) return exact(rel, dist, radius, lo, hi);
        const double half = x + 0.2 * x * x * x + kPad;
        const double mid = rough_wrap_angle(rough_bearing(rel.y(), rel.x()) - yaw_rad) - min_angle_rad;
        const double a0 = mid - half, a1 = mid + half;
        if (a1 < 0.0 || a0 > fov_rad) return false;  // then the exact window's edges are out of view too
        if (a1 < kUnsure || a0 > fov_rad - kUnsure) return exact(rel, dist, radius, lo, hi);
        return between(a0, a1, lo, hi);
    }
};

}  // namespace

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
    // Turning it is a chain of dependent multiplies and adds; casting a beam at the
    // arena's walls is divisions that need nothing of the chain but that beam. So each
    // block of beams is cast while the next block is turned, and the core runs both at
    // once. (Casting each beam right after turning it measured slower.)
    constexpr int kBlock = 8;
    const double cr = std::cos(out.resolution_rad), sr = std::sin(out.resolution_rad);
    double dx = std::cos(first), dy = std::sin(first);
    auto cast_block = [&](int from, int count) {
        ray_box_inside_each(origin, dirs.data() + from, count, scene.arena_width_m, scene.arena_height_m, ranges.data() + from);
    };
    for (int b = 0; b < n; b += kBlock) {
        for (int j = b, end = std::min(n, b + kBlock); j < end; ++j) {
            dirs[static_cast<std::size_t>(j)] = Vec2{dx, dy};
            const double nx = cr * dx - sr * dy, ny = sr * dx + cr * dy;
            dx = nx;
            dy = ny;
        }
        if (b > 0) cast_block(b - kBlock, kBlock);
    }
    const int last_block = (n - 1) / kBlock * kBlock;
    cast_block(last_block, n - last_block);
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
    const BeamWindow window{pose.yaw_rad, out.min_angle_rad, fov, out.resolution_rad, n,
                            fov <= kPi && std::abs(pose.yaw_rad) <= kPi};
    scene.robot_grid.for_each_near(origin, reach_any, [&](int other) {
        if (other == self) return;
        const double radius = scene.robot_radii_m[static_cast<std::size_t>(other)];
        const double reach = laser.max_range_m + radius;
        const Vec2 centre = scene.robot_positions[static_cast<std::size_t>(other)];
        const Vec2 rel = centre - origin;
        const double dist = rel.norm();
        if (dist > reach) return;
        int lo = 0, hi = n - 1;
        if (dist > radius && n > 1 && !window.covering(rel, dist, radius, lo, hi)) return;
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
