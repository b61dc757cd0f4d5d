// Changes to the world between steps: fault injection (moving bodies) and
// world events (robots and pucks added, removed, failed, recovered).
#include "simulation_impl.hpp"

#include "polygon.hpp"
#include "scene_shapes.hpp"

#include <algorithm>
#include <cmath>

namespace troupe {

bool Simulation::set_robot_pose(int robot, const Pose2& pose) {
    Impl& s = *impl_;
    if (robot < 0 || robot >= robot_count() || !s.inside_arena(pose, s.robots[static_cast<std::size_t>(robot)].model->body.radius_m)) return false;
    Impl::Robot& r = s.robots[static_cast<std::size_t>(robot)];
    // Any finite heading, wrapped: a huge one would reach Box2D as an infinite float.
    r.body->SetTransform(b2Vec2(static_cast<float>(pose.x_m), static_cast<float>(pose.y_m)),
                         static_cast<float>(wrap_angle(pose.yaw_rad)));
    r.body->SetAwake(true);
    s.place_carried(r);
    s.sense();
    return true;
}

bool Simulation::set_puck_pose(int puck, const Pose2& pose) {
    Impl& s = *impl_;
    if (puck < 0 || puck >= puck_count() || !s.inside_arena(pose, s.world.puck_model.radius_m)) return false;
    Impl::Puck& p = s.pucks[static_cast<std::size_t>(puck)];
    if (p.status == PuckStatus::Home || p.status == PuckStatus::Removed) return false;
    if (p.status == PuckStatus::Carried)
        for (Impl::Robot& r : s.robots)
            if (r.held_puck == puck) r.held_puck = -1;  // taken out of the gripper: it stays closed and empty
    p.status = PuckStatus::InArena;
    p.body->SetEnabled(true);
    p.body->SetTransform(b2Vec2(static_cast<float>(pose.x_m), static_cast<float>(pose.y_m)), 0.0f);
    p.body->SetLinearVelocity(b2Vec2(0, 0));
    p.body->SetAwake(true);
    s.sense();
    return true;
}

int Simulation::add_robot(const RobotDef& robot) {
    Impl& s = *impl_;
    if (robot.model < 0 || robot.model >= static_cast<int>(s.models.size())) return -1;
    if (!s.inside_arena(robot.start, s.models[static_cast<std::size_t>(robot.model)].body.radius_m)) return -1;
    RobotDef def = robot;
    def.start.yaw_rad = wrap_angle(def.start.yaw_rad);
    s.add_robot_body(def);
    s.sense();
    return robot_count() - 1;
}

int Simulation::add_puck(const PuckDef& puck) {
    Impl& s = *impl_;
    if (!s.inside_arena({puck.x_m, puck.y_m, 0.0}, s.world.puck_model.radius_m)) return -1;
    s.add_puck_body(puck);
    s.metric.add_to_total(puck.colour);
    s.sense();
    return puck_count() - 1;
}

bool Simulation::remove_puck(int puck) {
    Impl& s = *impl_;
    if (puck < 0 || puck >= puck_count()) return false;
    Impl::Puck& p = s.pucks[static_cast<std::size_t>(puck)];
    if (p.status == PuckStatus::Home || p.status == PuckStatus::Removed) return false;
    for (Impl::Robot& r : s.robots)
        if (r.held_puck == puck) r.held_puck = -1;  // taken out of the gripper: it stays closed and empty
    p.status = PuckStatus::Removed;
    p.body->SetEnabled(false);
    s.metric.remove_from_total(p.colour);
    s.sense();
    return true;
}

void Simulation::set_robot_enabled(int robot, bool enabled) {
    Impl::Robot& r = impl_->robots[static_cast<std::size_t>(robot)];
    r.enabled = enabled;
    if (!enabled) r.command = RobotCommand{};
}

bool Simulation::robot_enabled(int robot) const { return impl_->robots[static_cast<std::size_t>(robot)].enabled; }

bool Simulation::drop_held_puck(int robot) {
    Impl& s = *impl_;
    if (s.robots[static_cast<std::size_t>(robot)].held_puck < 0) return false;
    s.release(robot);
    s.sense();
    return true;
}

bool Simulation::is_free(const Vec2& p, double radius) const {
    const Impl& s = *impl_;
    if (!s.inside_arena({p.x(), p.y(), 0.0}, radius)) return false;
    for (const WallDef& wall : s.world.walls) {
        const Vec2 d = wall.to - wall.from;
        const double t = std::clamp((p - wall.from).dot(d) / d.squaredNorm(), 0.0, 1.0);
        if ((wall.from + t * d - p).norm() < radius) return false;
    }
    if (s.world.floor_plan && disc_meets_plan(*s.world.floor_plan, p, radius)) return false;
    // Clear of every obstacle and movable object too (none in most worlds): a joining robot or a moved puck is not put on one.
    for (const ObstacleDef& o : s.world.obstacles) {
        if (o.shape == ObstacleDef::Shape::Circle) {
            if ((o.centre - p).norm() < radius + o.radius_m) return false;
            continue;
        }
        if (disc_meets_polygon(o.vertices, p, radius)) return false;
    }
    for (const SceneObject& o : s.scene.objects)
        if ((nearest_on_object(o, p) - p).norm() < radius) return false;
    for (int i = 0; i < robot_count(); ++i)
        if ((robot_pose(i).position() - p).norm() < radius + s.robots[static_cast<std::size_t>(i)].model->body.radius_m) return false;
    for (int i = 0; i < puck_count(); ++i)
        if (s.pucks[static_cast<std::size_t>(i)].status == PuckStatus::InArena &&
            (s.position_of(i) - p).norm() < radius + s.world.puck_model.radius_m)
            return false;
    return true;
}

}  // namespace troupe
