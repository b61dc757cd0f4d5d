#include "devices/fiducial.hpp"

#include "scene_shapes.hpp"

#include <algorithm>
#include <cmath>

namespace troupe {

namespace {

#define TROUPE_FIDUCIAL_KEY(path, unit, lo, hi, field, meaning)                                  \
    NumberKey<FiducialDef> {                                                                      \
        path, unit, lo, hi, false, [](const FiducialDef& d) { return d.field; },                  \
            [](FiducialDef& d, double v) { d.field = v; }, meaning                                \
    }

const NumberKey<FiducialDef> kKeys[] = {
    TROUPE_FIDUCIAL_KEY("min_range_m", "m", 0.0, 100.0, min_range_m, "nearer targets are not reported (less than max_range_m)"),
    TROUPE_FIDUCIAL_KEY("max_range_m", "m", 0.01, 100.0, max_range_m, "farther targets are not reported"),
    TROUPE_FIDUCIAL_KEY("fov_deg", "deg", 1.0, 360.0, fov_deg, "field of view, centred on the finder's heading (360: all round)"),
    TROUPE_FIDUCIAL_KEY("range_noise_sd_m", "m", 0.0, 10.0, range_noise_sd_m,
                        "Gaussian noise on each range, from the device's own seeded stream"),
    TROUPE_FIDUCIAL_KEY("bearing_noise_sd_deg", "deg", 0.0, 180.0, bearing_noise_sd_deg,
                        "Gaussian noise on each bearing, from the same stream"),
};

#undef TROUPE_FIDUCIAL_KEY

struct Target {
    FiducialItem item;
    Vec2 at;
    int robot = -1;  // the robot's index; -1 for a beacon
};

bool hidden(const SensorScene& scene, int self, const Vec2& eye, const Target& t) {
    bool walled = false;
    scene.for_each_wall_near(eye, t.item.range_m, [&](const Segment& wall) {
        if (!walled && segments_cross(eye, t.at, wall)) walled = true;
    });
    if (walled) return true;
    if (sight_crosses_obstacle_or_object(scene, eye, t.at, -1)) return true;
    bool behind = false;
    scene.robot_grid.for_each_near(eye, t.item.range_m + scene.max_robot_radius_m, [&](int robot) {
        if (behind || robot == self || robot == t.robot) return;
        const auto k = static_cast<std::size_t>(robot);
        behind = segment_touches_disc(eye, t.at, scene.robot_positions[k], scene.robot_radii_m[k]);
    });
    return behind;
}

}  // namespace

std::span<const NumberKey<FiducialDef>> fiducial_keys() { return kKeys; }

std::vector<DeviceCone> cones_of(const FiducialDef& f) {
    return {{f.mount.x_m, f.mount.y_m, deg_to_rad(f.mount.yaw_deg), deg_to_rad(f.fov_deg), f.min_range_m, f.max_range_m}};
}

void sense(const FiducialDef& f, const SenseContext& ctx, FiducialData& out) {
    const SensorScene& scene = ctx.scene;
    const Pose2 pose = device_pose(ctx.body_pose, f.mount);
    const Vec2 eye = pose.position();
    const double half_fov = deg_to_rad(f.fov_deg) / 2;
    out.min_range_m = f.min_range_m;
    out.max_range_m = f.max_range_m;
    out.fov_rad = deg_to_rad(f.fov_deg);
    out.items.clear();

    thread_local std::vector<Target> seen;
    seen.clear();
    auto consider = [&](const Target& t) {
        if (t.item.range_m < f.min_range_m || t.item.range_m > f.max_range_m) return;
        if (std::abs(t.item.bearing_rad) > half_fov) return;
        if (f.occlusion && hidden(scene, ctx.self, eye, t)) return;
        seen.push_back(t);
    };
    auto target_at = [&](const Vec2& at, int id, FiducialKind kind, int robot) {
        const Vec2 rel = at - eye;
        return Target{{id, kind, rel.norm(), wrap_angle(std::atan2(rel.y(), rel.x()) - pose.yaw_rad), 0.0}, at, robot};
    };
    for (const BeaconDef& b : scene.beacons) consider(target_at({b.x_m, b.y_m}, b.id, FiducialKind::Beacon, -1));
    scene.robot_grid.for_each_near(eye, f.max_range_m, [&](int robot) {
        if (robot == ctx.self) return;
        const auto k = static_cast<std::size_t>(robot);
        Target t = target_at(scene.robot_positions[k], scene.robot_fiducial_ids[k], FiducialKind::Robot, robot);
        t.item.orientation_rad = wrap_angle(scene.robot_yaws_rad[k] - pose.yaw_rad);
        consider(t);
    });

    // The draws go by true range (then beacons before robots, then id, then index): the same order whatever the grid.
    std::sort(seen.begin(), seen.end(), [](const Target& a, const Target& b) {
        if (a.item.range_m != b.item.range_m) return a.item.range_m < b.item.range_m;
        if (a.item.kind != b.item.kind) return a.item.kind < b.item.kind;
        if (a.item.id != b.item.id) return a.item.id < b.item.id;
        return a.robot < b.robot;
    });
    Stream* const noise = ctx.noise;
    for (const Target& t : seen) {
        FiducialItem item = t.item;
        if (noise != nullptr && f.range_noise_sd_m > 0.0) item.range_m = std::max(0.0, item.range_m + noise->normal(f.range_noise_sd_m));
        if (noise != nullptr && f.bearing_noise_sd_deg > 0.0)
            item.bearing_rad = wrap_angle(item.bearing_rad + noise->normal(deg_to_rad(f.bearing_noise_sd_deg)));
        out.items.push_back(item);
    }
    std::stable_sort(out.items.begin(), out.items.end(),
                     [](const FiducialItem& a, const FiducialItem& b) { return a.range_m < b.range_m; });
}

}  // namespace troupe
