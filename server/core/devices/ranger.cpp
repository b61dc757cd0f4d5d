#include "devices/ranger.hpp"

#include "scene_shapes.hpp"

#include <algorithm>
#include <cmath>

namespace troupe {

namespace {

const NumberKey<RangerDef> kKeys[] = {
    {"fov_deg", "deg", 0.0, 180.0, false, [](const RangerDef& d) { return d.fov_deg; },
     [](RangerDef& d, double v) { d.fov_deg = v; }, "width of each beam's cone (0: a single ray)"},
    {"min_range_m", "m", 0.0, 100.0, false, [](const RangerDef& d) { return d.min_range_m; },
     [](RangerDef& d, double v) { d.min_range_m = v; }, "nearer hits read this"},
    {"max_range_m", "m", 0.001, 100.0, false, [](const RangerDef& d) { return d.max_range_m; },
     [](RangerDef& d, double v) { d.max_range_m = v; }, "nothing seen within this reads exactly this"},
    {"noise_sd_m", "m", 0.0, 10.0, false, [](const RangerDef& d) { return d.noise_sd_m; },
     [](RangerDef& d, double v) { d.noise_sd_m = v; }, "Gaussian noise on each hit, standard deviation (0: exact)"},
    {"rays_per_beam", "", 1.0, 64.0, true, [](const RangerDef& d) { return static_cast<double>(d.rays_per_beam); },
     [](RangerDef& d, double v) { d.rays_per_beam = static_cast<int>(v); }, "rays cast evenly across each cone"},
};

struct Ray {
    Vec2 origin;
    Vec2 dir;
};

}  // namespace

std::span<const NumberKey<RangerDef>> ranger_keys() { return kKeys; }

std::vector<DeviceMount> ring_beams(int count, double radius_m, double first_deg) {
    std::vector<double> bearings;
    for (int i = 0; i < count; ++i) bearings.push_back(first_deg + 360.0 * i / count);
    return ring_beams(bearings, radius_m);
}

std::vector<DeviceMount> ring_beams(std::span<const double> bearings_deg, double radius_m) {
    std::vector<DeviceMount> out;
    for (const double b : bearings_deg) {
        const double a = deg_to_rad(b);
        out.push_back({radius_m * std::cos(a), radius_m * std::sin(a), b});
    }
    return out;
}

DeviceMount beam_on_body(const RangerDef& ranger, const DeviceMount& beam) {
    const Pose2 mount{ranger.mount.x_m, ranger.mount.y_m, deg_to_rad(ranger.mount.yaw_deg)};
    const Vec2 at = mount.to_world({beam.x_m, beam.y_m});
    return {at.x(), at.y(), ranger.mount.yaw_deg + beam.yaw_deg};
}

double reach_m(const RangerDef& ranger) {
    double farthest = 0.0;
    for (const DeviceMount& b : ranger.beams) {
        const DeviceMount on = beam_on_body(ranger, b);
        farthest = std::max(farthest, std::hypot(on.x_m, on.y_m));
    }
    return ranger.max_range_m + farthest;
}

std::vector<DeviceCone> cones_of(const RangerDef& ranger) {
    std::vector<DeviceCone> out;
    for (const DeviceMount& b : ranger.beams) {
        const DeviceMount on = beam_on_body(ranger, b);
        out.push_back({on.x_m, on.y_m, deg_to_rad(on.yaw_deg), deg_to_rad(ranger.fov_deg), ranger.min_range_m, ranger.max_range_m});
    }
    return out;
}

void sense(const RangerDef& ranger, const SenseContext& ctx, RangerData& out) {
    const SensorScene& scene = ctx.scene;
    const std::size_t beams = ranger.beams.size();
    const int n = std::max(1, ranger.rays_per_beam);
    const auto rays = static_cast<std::size_t>(n);
    const double fov = deg_to_rad(ranger.fov_deg);
    const double step = n > 1 ? fov / (n - 1) : 0.0;
    out.fov_rad = fov;
    out.min_range_m = ranger.min_range_m;
    out.max_range_m = ranger.max_range_m;
    out.ranges_m.resize(beams);
    out.beams.resize(beams);

    // Every ray of every beam in the world frame, and its nearest hit so far.
    thread_local std::vector<Ray> ray;
    thread_local std::vector<double> hit;
    thread_local std::vector<Pose2> beam_pose;
    thread_local std::vector<const Segment*> walls;  // within reach of a beam's origin (and some beyond)
    thread_local ShapesNear shapes;                  // obstacle circles and objects within reach of it
    ray.resize(beams * rays);
    hit.resize(beams * rays);
    beam_pose.resize(beams);
    double farthest_m = 0.0;  // of a beam's origin from the body's centre
    for (std::size_t b = 0; b < beams; ++b) {
        const DeviceMount on = beam_on_body(ranger, ranger.beams[b]);
        out.beams[b] = on;
        farthest_m = std::max(farthest_m, std::hypot(on.x_m, on.y_m));
        const Vec2 origin = ctx.body_pose.to_world({on.x_m, on.y_m});
        const double yaw = wrap_angle(ctx.body_pose.yaw_rad + deg_to_rad(on.yaw_deg));
        beam_pose[b] = {origin.x(), origin.y(), yaw};
        const double first = n > 1 ? yaw - fov / 2 : yaw;
        walls.clear();
        scene.for_each_wall_near(origin, ranger.max_range_m, [&](const Segment& wall) { walls.push_back(&wall); });
        gather_shapes_near(scene, origin, ranger.max_range_m, shapes);
        const bool any_shape = !shapes.empty();
        for (std::size_t j = 0; j < rays; ++j) {
            const double a = first + step * static_cast<double>(j);
            Ray& r = ray[b * rays + j];
            r = {origin, {std::cos(a), std::sin(a)}};
            double d = ray_box_inside(origin, r.dir, scene.arena_width_m, scene.arena_height_m);
            for (const Segment* wall : walls) d = std::min(d, ray_segment(origin, r.dir, *wall));
            if (any_shape) d = std::min(d, ray_shapes(shapes, origin, r.dir));
            hit[b * rays + j] = d;
        }
    }

    // A disc meets only the beams whose cone it overlaps; only their rays are cast at it.
    const auto cast_at_disc = [&](const Vec2& centre, double radius) {
        for (std::size_t b = 0; b < beams; ++b) {
            const Vec2 rel = centre - beam_pose[b].position();
            const double dist = rel.norm();
            if (dist - radius > ranger.max_range_m) continue;
            if (dist > radius) {
                const double half = std::asin(radius / dist);
                const double off = std::abs(wrap_angle(std::atan2(rel.y(), rel.x()) - beam_pose[b].yaw_rad));
                if (off - half > fov / 2 + 1e-12) continue;
            }
            for (std::size_t j = 0; j < rays; ++j) {
                const Ray& r = ray[b * rays + j];
                hit[b * rays + j] = std::min(hit[b * rays + j], ray_disc(r.origin, r.dir, centre, radius));
            }
        }
    };
    const Vec2 centre = ctx.body_pose.position();
    const double around_m = farthest_m + ranger.max_range_m;
    scene.robot_grid.for_each_near(centre, around_m + scene.max_robot_radius_m, [&](int other) {
        if (other == ctx.self) return;
        const auto k = static_cast<std::size_t>(other);
        const double radius = scene.robot_radii_m[k];
        if ((scene.robot_positions[k] - centre).norm() - radius > around_m) return;
        cast_at_disc(scene.robot_positions[k], radius);
    });
    if (ranger.sees_pucks) {
        scene.puck_grid.for_each_near(centre, around_m + scene.puck_radius_m, [&](int p) {
            const auto k = static_cast<std::size_t>(p);
            if (!scene.puck_visible[k]) return;
            if ((scene.puck_positions[k] - centre).norm() - scene.puck_radius_m > around_m) return;
            cast_at_disc(scene.puck_positions[k], scene.puck_radius_m);
        });
    }

    Stream* const noise = ranger.noise_sd_m > 0.0 ? ctx.noise : nullptr;
    for (std::size_t b = 0; b < beams; ++b) {
        double nearest = kNoHit;
        for (std::size_t j = 0; j < rays; ++j) nearest = std::min(nearest, hit[b * rays + j]);
        double r = ranger.max_range_m;
        if (nearest < ranger.max_range_m) {
            r = nearest;
            if (noise != nullptr) r += noise->normal(ranger.noise_sd_m);
            r = std::clamp(r, ranger.min_range_m, ranger.max_range_m);
        }
        out.ranges_m[b] = static_cast<float>(r);
    }
}

}  // namespace troupe
