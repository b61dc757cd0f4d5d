// What the sensor models ask of the scene's obstacle circles and movable
// objects: the first hit along a ray, whether a line of sight crosses one,
// and the nearest point of one to the body (bumpers). Walls and obstacle
// polygons' edges are segments in SensorScene::interior_walls, not here.
// A world without obstacles or objects has empty lists: every answer is
// "nothing", so its readings are exactly those of before.
#pragma once

#include "sensor_scene.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace troupe {

// Distance along the unit direction dir from origin to the object, or kNoHit (0 from inside it).
inline double ray_object(const Vec2& origin, const Vec2& dir, const SceneObject& o) {
    if (!o.box) return ray_disc(origin, dir, o.pose.position(), o.radius_m);
    const Vec2 lo = o.pose.to_local(origin);
    const double c = std::cos(o.pose.yaw_rad), s = std::sin(o.pose.yaw_rad);
    const Vec2 ld{c * dir.x() + s * dir.y(), -s * dir.x() + c * dir.y()};
    const double half[2] = {o.half_length_m, o.half_width_m};
    double t_in = -kNoHit, t_out = kNoHit;
    for (int a = 0; a < 2; ++a) {
        if (std::abs(ld[a]) < 1e-12) {
            if (std::abs(lo[a]) > half[a]) return kNoHit;
            continue;
        }
        double t1 = (-half[a] - lo[a]) / ld[a], t2 = (half[a] - lo[a]) / ld[a];
        if (t1 > t2) std::swap(t1, t2);
        t_in = std::max(t_in, t1);
        t_out = std::min(t_out, t2);
    }
    if (t_in > t_out || t_out < 0.0) return kNoHit;
    return std::max(t_in, 0.0);
}

// The obstacle circles and objects within reach_m of a sensor's origin, gathered
// once per scan so that each ray tests only these (none in most worlds).
struct ShapesNear {
    std::vector<const SceneDisc*> discs;
    std::vector<const SceneObject*> objects;
    bool empty() const { return discs.empty() && objects.empty(); }
};

inline void gather_shapes_near(const SensorScene& scene, const Vec2& origin, double reach_m, ShapesNear& out) {
    out.discs.clear();
    out.objects.clear();
    for (const SceneDisc& d : scene.static_discs)
        if ((d.centre - origin).norm() - d.radius_m <= reach_m) out.discs.push_back(&d);
    for (const SceneObject& o : scene.objects)
        if ((o.pose.position() - origin).norm() - o.radius_m <= reach_m) out.objects.push_back(&o);
}

// The first of the gathered circles and objects along the ray, or kNoHit.
inline double ray_shapes(const ShapesNear& near, const Vec2& origin, const Vec2& dir) {
    double t = kNoHit;
    for (const SceneDisc* d : near.discs) t = std::min(t, ray_disc(origin, dir, d->centre, d->radius_m));
    for (const SceneObject* o : near.objects) t = std::min(t, ray_object(origin, dir, *o));
    return t;
}

// True when the segment from p to q passes through an obstacle circle or an
// object other than skip_object (the target itself, -1 for none).
inline bool sight_crosses_obstacle_or_object(const SensorScene& scene, const Vec2& p, const Vec2& q, int skip_object) {
    for (const SceneDisc& d : scene.static_discs)
        if (segment_touches_disc(p, q, d.centre, d.radius_m)) return true;
    const Vec2 span = q - p;
    const double len = span.norm();
    if (len <= 0.0) return false;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        if (static_cast<int>(i) == skip_object) continue;
        const SceneObject& o = scene.objects[i];
        if (!segment_touches_disc(p, q, o.pose.position(), o.radius_m)) continue;
        if (!o.box || ray_object(p, span / len, o) <= len) return true;
    }
    return false;
}

// The point of the object's outline nearest p (p itself when inside).
inline Vec2 nearest_on_object(const SceneObject& o, const Vec2& p) {
    const Vec2 rel = p - o.pose.position();
    if (!o.box) {
        const double d = rel.norm();
        return d <= o.radius_m ? p : o.pose.position() + rel * (o.radius_m / d);
    }
    const Vec2 local = o.pose.to_local(p);
    return o.pose.to_world({std::clamp(local.x(), -o.half_length_m, o.half_length_m),
                            std::clamp(local.y(), -o.half_width_m, o.half_width_m)});
}

}  // namespace troupe
