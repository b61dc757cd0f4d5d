#include "devices/bumper.hpp"

#include "scene_shapes.hpp"

#include <algorithm>
#include <cmath>

namespace troupe {

namespace {

const NumberKey<BumperDef> kKeys[] = {
    {"contact_tolerance_m", "m", 0.0, 0.1, false, [](const BumperDef& d) { return d.contact_tolerance_m; },
     [](BumperDef& d, double v) { d.contact_tolerance_m = v; }, "a gap of at most this between the body and a thing is a touch"},
};

// The nearest point of segment s to p.
Vec2 nearest_on(const Segment& s, const Vec2& p) {
    const Vec2 d = s.b - s.a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0) : 0.0;
    return s.a + t * d;
}

}  // namespace

std::span<const NumberKey<BumperDef>> bumper_keys() { return kKeys; }

std::vector<BumperSegment> even_segments(int count) {
    std::vector<BumperSegment> out;
    const double width = 360.0 / count;
    for (int i = 0; i < count; ++i) out.push_back({i * width - width / 2, i * width + width / 2});
    return out;
}

bool segment_holds(const BumperSegment& s, double bearing_rad) {
    const double width = s.end_deg - s.start_deg;
    if (width >= 360.0) return true;
    double from_start = std::fmod(rad_to_deg(bearing_rad) - s.start_deg, 360.0);
    if (from_start < 0.0) from_start += 360.0;
    return from_start <= width;
}

std::vector<DeviceCone> cones_of(const BumperDef& b, double body_radius_m) {
    std::vector<DeviceCone> out;
    for (const BumperSegment& s : b.segments)
        out.push_back({0.0, 0.0, deg_to_rad((s.start_deg + s.end_deg) / 2), deg_to_rad(s.end_deg - s.start_deg),
                       body_radius_m, body_radius_m + b.contact_tolerance_m});
    return out;
}

void sense(const BumperDef& bumper, const SenseContext& ctx, BumperData& out) {
    const SensorScene& scene = ctx.scene;
    out.segments = bumper.segments;
    out.pressed.assign(bumper.segments.size(), 0);
    const Vec2 c = ctx.body_pose.position();
    const double touch_m = ctx.body_radius_m + bumper.contact_tolerance_m;
    // A contact at world direction rel (from the body's centre) presses the segments holding its bearing.
    const auto press = [&](const Vec2& rel) {
        const double bearing = wrap_angle(std::atan2(rel.y(), rel.x()) - ctx.body_pose.yaw_rad);
        for (std::size_t s = 0; s < bumper.segments.size(); ++s)
            if (segment_holds(bumper.segments[s], bearing)) out.pressed[s] = 1;
    };

    if (c.x() <= touch_m) press({-1.0, 0.0});
    if (scene.arena_width_m - c.x() <= touch_m) press({1.0, 0.0});
    if (c.y() <= touch_m) press({0.0, -1.0});
    if (scene.arena_height_m - c.y() <= touch_m) press({0.0, 1.0});
    scene.for_each_wall_near(c, touch_m, [&](const Segment& wall) {
        const Vec2 rel = nearest_on(wall, c) - c;
        if (rel.norm() <= touch_m && rel.norm() > 0.0) press(rel);
    });
    for (const SceneDisc& d : scene.static_discs) {
        const Vec2 rel = d.centre - c;
        if (rel.norm() <= touch_m + d.radius_m && rel.norm() > 0.0) press(rel);
    }
    for (const SceneObject& o : scene.objects) {
        const Vec2 rel = nearest_on_object(o, c) - c;
        if (rel.norm() <= touch_m && rel.norm() > 0.0) press(rel);
    }
    scene.robot_grid.for_each_near(c, touch_m + scene.max_robot_radius_m, [&](int other) {
        if (other == ctx.self) return;
        const auto k = static_cast<std::size_t>(other);
        const Vec2 rel = scene.robot_positions[k] - c;
        const double dist = rel.norm();
        if (dist <= touch_m + scene.robot_radii_m[k] && dist > 0.0) press(rel);
    });
    scene.puck_grid.for_each_near(c, touch_m + scene.puck_radius_m, [&](int p) {
        const auto k = static_cast<std::size_t>(p);
        if (!scene.puck_visible[k]) return;
        const Vec2 rel = scene.puck_positions[k] - c;
        const double dist = rel.norm();
        if (dist <= touch_m + scene.puck_radius_m && dist > 0.0) press(rel);
    });
}

}  // namespace troupe
