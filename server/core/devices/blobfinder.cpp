#include "devices/blobfinder.hpp"

#include <algorithm>
#include <cmath>

namespace troupe {

namespace {

struct Candidate {
    int puck;
    double range_m;
    double bearing_rad;
    Vec2 position;
};

bool occluded(const SensorScene& scene, int self, const Vec2& eye, const Candidate& target,
              const std::vector<Candidate>& near) {
    bool walled = false;
    scene.for_each_wall_near(eye, target.range_m, [&](const Segment& wall) {
        if (!walled && segments_cross(eye, target.position, wall)) walled = true;
    });
    if (walled) return true;
    for (const Candidate& other : near) {
        if (other.puck == target.puck || other.range_m >= target.range_m) continue;
        if (segment_touches_disc(eye, target.position, other.position, scene.puck_radius_m)) return true;
    }
    bool hidden = false;
    scene.robot_grid.for_each_near(eye, target.range_m + scene.max_robot_radius_m, [&](int robot) {
        if (hidden || robot == self) return;
        hidden = segment_touches_disc(eye, target.position, scene.robot_positions[static_cast<std::size_t>(robot)],
                                      scene.robot_radii_m[static_cast<std::size_t>(robot)]);
    });
    return hidden;
}

Blob make_blob(const CameraDef& camera, const SensorScene& scene, const Candidate& c, Colour colour) {
    const double w = camera.image_width_px, h = camera.image_height_px;
    const double focal_px = (w / 2) / std::tan(deg_to_rad(camera.fov_deg) / 2);
    const double forward_m = std::max(c.range_m * std::cos(c.bearing_rad), 1e-3);
    const double cx = w / 2 - focal_px * std::tan(c.bearing_rad);
    const double ratio = std::min(scene.puck_radius_m / std::max(c.range_m, 1e-6), 0.999);
    const double half_w = focal_px * ratio / std::sqrt(1.0 - ratio * ratio);
    const double top = h / 2 + focal_px * (camera.height_m - scene.puck_height_m) / forward_m;
    const double bottom = h / 2 + focal_px * camera.height_m / forward_m;

    auto clamp_px = [](double v, double hi) { return static_cast<int>(std::clamp(std::floor(v), 0.0, hi - 1)); };
    Blob b;
    b.colour = colour;
    b.left_px = clamp_px(cx - half_w, w);
    b.right_px = clamp_px(cx + half_w, w);
    b.top_px = clamp_px(top, h);
    b.bottom_px = clamp_px(bottom, h);
    b.x_px = (b.left_px + b.right_px) / 2;
    b.y_px = (b.top_px + b.bottom_px) / 2;
    b.area_px = (b.right_px - b.left_px + 1) * (b.bottom_px - b.top_px + 1);
    b.range_m = c.range_m;
    b.bearing_rad = c.bearing_rad;
    return b;
}

}  // namespace

std::vector<DeviceCone> cones_of(const CameraDef& camera) {
    return {{camera.mount.x_m, camera.mount.y_m, deg_to_rad(camera.mount.yaw_deg), deg_to_rad(camera.fov_deg), 0.0,
             camera.max_range_m}};
}

void sense(const CameraDef& camera, const SenseContext& ctx, BlobfinderData& out) {
    const SensorScene& scene = ctx.scene;
    const int self = ctx.self;
    const Pose2 pose = device_pose(ctx.body_pose, camera.mount);
    Stream* const noise = ctx.noise;
    out.width_px = camera.image_width_px;
    out.height_px = camera.image_height_px;
    out.blobs.clear();

    const Vec2 eye = pose.position();
    const double half_fov = deg_to_rad(camera.fov_deg) / 2;
    thread_local std::vector<Candidate> near;  // every visible puck in range, any bearing
    near.clear();
    scene.puck_grid.for_each_near(eye, camera.max_range_m, [&](int p) {
        const Vec2 pos = scene.puck_positions[static_cast<std::size_t>(p)];
        const Vec2 rel = pos - eye;
        const double range = rel.norm();
        if (range > camera.max_range_m) return;
        const double bearing = wrap_angle(std::atan2(rel.y(), rel.x()) - pose.yaw_rad);
        near.push_back({p, range, bearing, pos});
    });
    std::sort(near.begin(), near.end(), [](const Candidate& a, const Candidate& b) {
        return a.range_m != b.range_m ? a.range_m < b.range_m : a.puck < b.puck;
    });

    for (const Candidate& c : near) {
        if (std::abs(c.bearing_rad) > half_fov) continue;
        if (camera.occlusion && occluded(scene, self, eye, c, near)) continue;
        Blob b = make_blob(camera, scene, c, scene.puck_colours[static_cast<std::size_t>(c.puck)]);
        if (noise != nullptr && camera.range_noise_sd_m > 0.0)
            b.range_m = std::max(0.0, b.range_m + noise->normal(camera.range_noise_sd_m));
        out.blobs.push_back(b);
    }
}

}  // namespace troupe
