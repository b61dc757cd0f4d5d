#include "devices/blobfinder.hpp"

#include "scene_shapes.hpp"

#include <algorithm>
#include <cmath>

namespace troupe {

namespace {

struct Candidate {
    int puck;  // -1 for an object
    double range_m;
    double bearing_rad;
    Vec2 position;
    int object = -1;  // the object's index when it is one
};

bool occluded(const SensorScene& scene, int self, const Vec2& eye, const Candidate& target,
              const std::vector<Candidate>& near) {
    bool walled = false;
    scene.for_each_wall_near(eye, target.range_m, [&](const Segment& wall) {
        if (!walled && segments_cross(eye, target.position, wall)) walled = true;
    });
    if (walled) return true;
    if (sight_crosses_obstacle_or_object(scene, eye, target.position, target.object)) return true;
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

// The blob of a thing of that apparent radius and height (a puck's, or an object's seen from the camera).
Blob make_blob(const CameraDef& camera, const Candidate& c, double radius_m, double height_m, Colour colour) {
    const double w = camera.image_width_px, h = camera.image_height_px;
    const double focal_px = (w / 2) / std::tan(deg_to_rad(camera.fov_deg) / 2);
    const double forward_m = std::max(c.range_m * std::cos(c.bearing_rad), 1e-3);
    const double cx = w / 2 - focal_px * std::tan(c.bearing_rad);
    const double ratio = std::min(radius_m / std::max(c.range_m, 1e-6), 0.999);
    const double half_w = focal_px * ratio / std::sqrt(1.0 - ratio * ratio);
    const double top = h / 2 + focal_px * (camera.height_m - height_m) / forward_m;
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

// How far an object reaches either side of the line of sight to its centre, metres.
double apparent_radius_m(const SceneObject& o, const Vec2& eye) {
    if (!o.box) return o.radius_m;
    const Vec2 sight = o.pose.position() - eye;
    const double len = sight.norm();
    if (len <= 0.0) return o.radius_m;
    const Vec2 across{-sight.y() / len, sight.x() / len};
    double widest = 0.0;
    for (const double sx : {-1.0, 1.0})
        for (const double sy : {-1.0, 1.0}) {
            const Vec2 corner = o.pose.to_world({sx * o.half_length_m, sy * o.half_width_m});
            widest = std::max(widest, std::abs((corner - o.pose.position()).dot(across)));
        }
    return widest;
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

    // Objects of a kind with a colour, in range, merged after the pucks of equal range.
    thread_local std::vector<Candidate> seen;
    seen.assign(near.begin(), near.end());
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const SceneObject& o = scene.objects[i];
        if (o.colour_rgb < 0) continue;
        const Vec2 rel = o.pose.position() - eye;
        const double range = rel.norm();
        if (range > camera.max_range_m) continue;
        seen.push_back({-1, range, wrap_angle(std::atan2(rel.y(), rel.x()) - pose.yaw_rad), o.pose.position(), static_cast<int>(i)});
    }
    if (seen.size() > near.size())
        std::stable_sort(seen.begin(), seen.end(), [](const Candidate& a, const Candidate& b) { return a.range_m < b.range_m; });

    for (const Candidate& c : seen) {
        if (std::abs(c.bearing_rad) > half_fov) continue;
        if (camera.occlusion && occluded(scene, self, eye, c, near)) continue;
        Blob b;
        if (c.object < 0) {
            b = make_blob(camera, c, scene.puck_radius_m, scene.puck_height_m, scene.puck_colours[static_cast<std::size_t>(c.puck)]);
        } else {  // an object stands at least as tall as the camera: its blob reaches the image's middle row
            const SceneObject& o = scene.objects[static_cast<std::size_t>(c.object)];
            b = make_blob(camera, c, apparent_radius_m(o, eye), camera.height_m, Colour::Red);
            b.object = c.object;
            b.object_rgb = o.colour_rgb;
        }
        if (noise != nullptr && camera.range_noise_sd_m > 0.0)
            b.range_m = std::max(0.0, b.range_m + noise->normal(camera.range_noise_sd_m));
        out.blobs.push_back(b);
    }
}

}  // namespace troupe
