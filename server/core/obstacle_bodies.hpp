// The Box2D side of obstacles and movable objects: static fixtures for the
// obstacles (polygons cut into triangles, circles) on the ground body, a
// dynamic body per object, and what the sensor scene holds of each. Only the
// Simulation's inside (simulation_impl.hpp) uses it.
#pragma once

#include "sensor_scene.hpp"
#include "world_def.hpp"

#include <box2d/box2d.h>

#include <vector>

namespace troupe {

// Adds each obstacle's fixtures to the static body, in the world's order.
void add_obstacle_fixtures(b2Body* ground, const std::vector<ObstacleDef>& obstacles);

// The obstacles as the sensors see them: polygon edges appended to walls, circles to discs.
void add_obstacles_to_scene(const std::vector<ObstacleDef>& obstacles, std::vector<Segment>& walls,
                            std::vector<SceneDisc>& discs);

// A movable object's dynamic body at its start pose.
b2Body* make_object_body(b2World& physics, const ObjectKindDef& kind, const Pose2& start);

// The object of that kind at pose, as the sensors see it.
SceneObject scene_object_of(const ObjectKindDef& kind, const Pose2& pose);

}  // namespace troupe
