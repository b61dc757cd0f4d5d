#include "obstacle_bodies.hpp"

#include "polygon.hpp"

namespace troupe {

namespace {

b2Vec2 b2_of(const Vec2& v) { return {static_cast<float>(v.x()), static_cast<float>(v.y())}; }

// Box2D welds points closer than half its linear slop and refuses a piece without area:
// such a sliver of a triangulation is left out (its neighbours and the edges the sensors see remain).
bool box2d_takes(const Triangle& t) {
    const double min_side = std::min({(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()});
    const double area = 0.5 * std::abs((t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x());
    return min_side > 4.0 * b2_linearSlop && area > 1e-5;
}

}  // namespace

void add_obstacle_fixtures(b2Body* ground, const std::vector<ObstacleDef>& obstacles) {
    for (const ObstacleDef& o : obstacles) {
        b2FixtureDef fd;
        fd.friction = 0.3f;
        if (o.shape == ObstacleDef::Shape::Circle) {
            b2CircleShape shape;
            shape.m_p = b2_of(o.centre);
            shape.m_radius = static_cast<float>(o.radius_m);
            fd.shape = &shape;
            ground->CreateFixture(&fd);
            continue;
        }
        for (const Triangle& t : triangulate(o.vertices)) {
            if (!box2d_takes(t)) continue;
            const b2Vec2 points[3] = {b2_of(t[0]), b2_of(t[1]), b2_of(t[2])};
            b2PolygonShape shape;
            shape.Set(points, 3);
            fd.shape = &shape;
            ground->CreateFixture(&fd);
        }
    }
}

void add_obstacles_to_scene(const std::vector<ObstacleDef>& obstacles, std::vector<Segment>& walls,
                            std::vector<SceneDisc>& discs) {
    for (const ObstacleDef& o : obstacles) {
        if (o.shape == ObstacleDef::Shape::Circle) {
            discs.push_back({o.centre, o.radius_m});
            continue;
        }
        for (const Segment& s : polygon_edges(o.vertices)) walls.push_back(s);
    }
}

b2Body* make_object_body(b2World& physics, const ObjectKindDef& kind, const Pose2& start) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position = b2_of(start.position());
    def.angle = static_cast<float>(start.yaw_rad);
    def.linearDamping = static_cast<float>(kind.floor_damping_per_s);
    def.angularDamping = static_cast<float>(kind.floor_damping_per_s);
    b2Body* body = physics.CreateBody(&def);
    b2FixtureDef fd;
    fd.friction = static_cast<float>(kind.friction);
    if (kind.shape == ObjectKindDef::Shape::Disc) {
        b2CircleShape shape;
        shape.m_radius = static_cast<float>(kind.radius_m);
        fd.shape = &shape;
        fd.density = static_cast<float>(kind.mass_kg / (kPi * kind.radius_m * kind.radius_m));
        body->CreateFixture(&fd);
    } else {
        b2PolygonShape shape;
        shape.SetAsBox(static_cast<float>(kind.length_m / 2), static_cast<float>(kind.width_m / 2));
        fd.shape = &shape;
        fd.density = static_cast<float>(kind.mass_kg / (kind.length_m * kind.width_m));
        body->CreateFixture(&fd);
    }
    return body;
}

SceneObject scene_object_of(const ObjectKindDef& kind, const Pose2& pose) {
    SceneObject o;
    o.pose = pose;
    o.box = kind.shape == ObjectKindDef::Shape::Box;
    o.half_length_m = kind.length_m / 2;
    o.half_width_m = kind.width_m / 2;
    o.radius_m = kind.bound_radius_m();
    o.colour_rgb = kind.colour_rgb ? *kind.colour_rgb : -1;
    return o;
}

}  // namespace troupe
