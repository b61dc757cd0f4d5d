// The Simulation's inside: its Box2D world, robots and pucks, and the steps
// of the tick order (simulation.hpp). Shared by simulation.cpp (stepping and
// queries) and simulation_changes.cpp (fault injection and world events);
// nothing outside the core includes it.
#pragma once

#include "simulation.hpp"

#include "devices/sense_devices.hpp"
#include "floor_plan.hpp"
#include "obstacle_bodies.hpp"
#include "rng.hpp"
#include "sensor_scene.hpp"
#include "worker_pool.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace troupe {

// A duration as whole steps, at least one.
inline int sim_steps_for(double seconds, double step_s) { return std::max(1, static_cast<int>(std::lround(seconds / step_s))); }

struct Simulation::Impl {
    struct Robot {
        b2Body* body = nullptr;
        const RobotModel* model = nullptr;  // into Impl::models
        Pose2 start;
        RobotCommand command;
        std::optional<GripperModel> gripper;  // none: the model has no gripper
        int held_puck = -1;
        DeviceStreams noise;
        RobotReadings readings;
        bool enabled = true;  // false: failed, motors off, commands ignored
    };
    struct Puck {
        b2Body* body = nullptr;
        Colour colour;
        PuckStatus status = PuckStatus::InArena;
    };
    struct Object {
        b2Body* body = nullptr;
        int kind = 0;  // into world.object_kinds
    };

    WorldDef world;
    std::vector<RobotModel> models;  // world.models(), fixed for the trial
    b2World physics{b2Vec2(0.0f, 0.0f)};
    std::vector<Robot> robots;
    std::vector<Puck> pucks;
    std::vector<Object> objects;  // movable objects: bodies made after every robot and puck of the file
    SensorScene scene;
    SequentialUtility metric;
    std::vector<Deposit> deposits;
    std::vector<Colour> step_deposit_colours;
    SimStepEvents step_events;     // of the step being taken, or of the last one
    SimStepEvents pending_events;  // made between steps (world events): they belong to the next one
    bool stepping = false;
    std::unique_ptr<WorkerPool> pool;  // none: sensing on the caller's thread
    StepProfile* profile = nullptr;    // the caller's, while attached
    std::uint64_t seed;
    std::int64_t step = 0;
    EndReason end = EndReason::Running;

    Impl(const WorldDef& w, std::uint64_t trial_seed)
        : world(w), models(w.models()),
          scene(w.arena.width_m, w.arena.height_m, std::max(1.0, robot_reach_m(models) / 4), std::max(0.5, puck_reach_m(models))),
          metric(w.puck_totals()), seed(trial_seed) {
        build_walls();
        scene.puck_radius_m = w.puck_model.radius_m;
        scene.puck_height_m = w.puck_model.height_m;
        for (const WallDef& wall : w.walls) scene.interior_walls.push_back({wall.from, wall.to});
        if (w.floor_plan) {  // its outline, after the segment walls
            const std::vector<Segment> outline = outline_segments(*w.floor_plan);
            scene.interior_walls.insert(scene.interior_walls.end(), outline.begin(), outline.end());
        }
        add_obstacles_to_scene(w.obstacles, scene.interior_walls, scene.static_discs);
        scene.index_walls();
        scene.beacons = w.beacons;
        world.robots.clear();
        world.pucks.clear();
        robots.reserve(w.robots.size());
        for (const RobotDef& def : w.robots) add_robot_body(def);
        pucks.reserve(w.pucks.size());
        for (const PuckDef& def : w.pucks) add_puck_body(def);
        objects.reserve(w.objects.size());
        for (const ObjectDef& def : w.objects) {
            const ObjectKindDef& kind = w.object_kinds[static_cast<std::size_t>(def.kind)];
            objects.push_back({make_object_body(physics, kind, def.start), def.kind});
            scene.objects.push_back(scene_object_of(kind, def.start));
        }
        sense();
    }

    // A robot (at start, or joining during the trial): its body, gripper and noise streams.
    void add_robot_body(const RobotDef& def) {
        Robot r;
        r.model = &models[static_cast<std::size_t>(def.model)];
        r.start = def.start;
        if (const auto& g = r.model->devices.gripper)
            r.gripper.emplace(sim_steps_for(g->paddle_time_s, world.time_step_s), sim_steps_for(g->lift_time_s, world.time_step_s));
        r.body = make_disc(def.start, r.model->body.radius_m, r.model->body.mass_kg, 0.0f, 0.3f);
        r.noise = make_device_streams(r.model->devices, seed, def.name);
        if (!r.gripper) r.readings.gripper = {PaddleState::None, LiftState::None, false, 0};
        robots.push_back(std::move(r));
        world.robots.push_back(def);
        scene.robot_present.push_back(1);
        scene.robot_positions.push_back(def.start.position());
        scene.robot_yaws_rad.push_back(def.start.yaw_rad);
        scene.robot_fiducial_ids.push_back(fiducial_id_of(def, static_cast<int>(robots.size()) - 1));
        scene.robot_radii_m.push_back(robots.back().model->body.radius_m);
        scene.max_robot_radius_m = std::max(scene.max_robot_radius_m, robots.back().model->body.radius_m);
    }

    void add_puck_body(const PuckDef& def) {
        Puck p;
        p.colour = def.colour;
        p.body = make_disc({def.x_m, def.y_m, 0.0}, world.puck_model.radius_m, world.puck_model.mass_kg,
                           static_cast<float>(world.puck_model.floor_damping_per_s), 0.1f);
        pucks.push_back(p);
        world.pucks.push_back(def);
        scene.puck_positions.push_back({def.x_m, def.y_m});
        scene.puck_visible.push_back(1);
        scene.puck_colours.push_back(def.colour);
    }

    void build_walls() {
        b2BodyDef def;
        b2Body* ground = physics.CreateBody(&def);
        const float w = static_cast<float>(world.arena.width_m), h = static_cast<float>(world.arena.height_m);
        auto edge = [&](b2Vec2 a, b2Vec2 b) {
            b2EdgeShape shape;
            shape.SetTwoSided(a, b);
            b2FixtureDef fd;
            fd.shape = &shape;
            fd.friction = 0.3f;
            ground->CreateFixture(&fd);
        };
        edge({0, 0}, {w, 0});
        edge({w, 0}, {w, h});
        edge({w, h}, {0, h});
        edge({0, h}, {0, 0});
        for (const WallDef& wall : world.walls)
            edge({static_cast<float>(wall.from.x()), static_cast<float>(wall.from.y())},
                 {static_cast<float>(wall.to.x()), static_cast<float>(wall.to.y())});
        if (world.floor_plan) {  // merged rectangles of wall pixels as static boxes on the same body
            for (const PixelRect& px : merge_occupied(*world.floor_plan)) {
                const RectDef r = world_rect(*world.floor_plan, px);
                b2PolygonShape shape;
                shape.SetAsBox(static_cast<float>((r.x_max_m - r.x_min_m) / 2), static_cast<float>((r.y_max_m - r.y_min_m) / 2),
                               b2Vec2(static_cast<float>(r.centre().x()), static_cast<float>(r.centre().y())), 0.0f);
                b2FixtureDef fd;
                fd.shape = &shape;
                fd.friction = 0.3f;
                ground->CreateFixture(&fd);
            }
        }
        add_obstacle_fixtures(ground, world.obstacles);  // after the walls: a world without obstacles adds none
    }

    b2Body* make_disc(const Pose2& pose, double radius, double mass, float damping, float friction) {
        b2BodyDef def;
        def.type = b2_dynamicBody;
        def.position.Set(static_cast<float>(pose.x_m), static_cast<float>(pose.y_m));
        def.angle = static_cast<float>(pose.yaw_rad);
        def.linearDamping = damping;
        def.angularDamping = damping;
        b2Body* body = physics.CreateBody(&def);
        b2CircleShape shape;
        shape.m_radius = static_cast<float>(radius);
        b2FixtureDef fd;
        fd.shape = &shape;
        fd.density = static_cast<float>(mass / (kPi * radius * radius));
        fd.friction = friction;
        body->CreateFixture(&fd);
        return body;
    }

    static Pose2 pose_of(const b2Body* body) {
        const b2Vec2 p = body->GetPosition();
        return {p.x, p.y, wrap_angle(body->GetAngle())};
    }

    Vec2 gripper_point(const Robot& r) const {
        return carry_point(r.model->body.radius_m, world.puck_model.radius_m, pose_of(r.body));
    }

    // The puck on the floor in the robot's break-beam zone nearest the zone's centre; -1 when none.
    int puck_in_beam(const Robot& r) const {
        if (!r.model->devices.gripper) return -1;
        const GripperDef& g = *r.model->devices.gripper;
        const double body_radius = r.model->body.radius_m;
        const Pose2 pose = pose_of(r.body);
        const Vec2 centre = beam_zone_centre(g, body_radius, pose);
        int best = -1;
        double best_d2 = kNoHit;
        scene.puck_grid.for_each_near(centre, beam_zone_query_m(g), [&](int p) {
            if (pucks[static_cast<std::size_t>(p)].status != PuckStatus::InArena) return;
            const Vec2 pos = position_of(p);
            if (!in_beam_zone(g, body_radius, pose, pos)) return;
            const double d2 = (pos - centre).squaredNorm();
            if (d2 < best_d2) { best_d2 = d2; best = p; }
        });
        return best;
    }

    Vec2 position_of(int puck) const {
        const b2Vec2 p = pucks[static_cast<std::size_t>(puck)].body->GetPosition();
        return {p.x, p.y};
    }

    Vec2 clamp_inside(const Vec2& p, double margin) const {
        return {std::clamp(p.x(), margin, world.arena.width_m - margin),
                std::clamp(p.y(), margin, world.arena.height_m - margin)};
    }

    void grip(int robot, int puck) {
        Robot& r = robots[static_cast<std::size_t>(robot)];
        Puck& p = pucks[static_cast<std::size_t>(puck)];
        r.held_puck = puck;
        events_now().grasps.push_back({robot, puck});
        p.status = PuckStatus::Carried;
        p.body->SetEnabled(false);
        place_carried(r);
    }

    void release(int robot) {
        Robot& r = robots[static_cast<std::size_t>(robot)];
        const int puck = r.held_puck;
        r.held_puck = -1;
        Puck& p = pucks[static_cast<std::size_t>(puck)];
        const Vec2 at = clamp_inside(gripper_point(r), world.puck_model.radius_m);
        p.body->SetTransform(b2Vec2(static_cast<float>(at.x()), static_cast<float>(at.y())), 0.0f);
        p.body->SetLinearVelocity(b2Vec2(0, 0));
        p.body->SetAngularVelocity(0);
        const bool home = world.in_a_home(at.x(), at.y());
        events_now().releases.push_back({robot, puck, home});
        if (home) {
            p.status = PuckStatus::Home;  // removed from the arena, counted
            deposits.push_back({step, p.colour, robot, puck, 0.0});
            step_deposit_colours.push_back(p.colour);
        } else {
            p.status = PuckStatus::InArena;
            p.body->SetEnabled(true);
        }
    }

    void place_carried(Robot& r) {
        if (r.held_puck < 0) return;
        const Vec2 at = gripper_point(r);
        pucks[static_cast<std::size_t>(r.held_puck)].body->SetTransform(
            b2Vec2(static_cast<float>(at.x()), static_cast<float>(at.y())), 0.0f);
    }

    SimStepEvents& events_now() { return stepping ? step_events : pending_events; }

    void actuate() {
        for (std::size_t i = 0; i < robots.size(); ++i) {
            Robot& r = robots[i];
            if (!r.enabled) {  // failed: motors off, gripper still
                r.body->SetLinearVelocity(b2Vec2(0, 0));
                r.body->SetAngularVelocity(0);
                r.command.gripper = GripperAction::None;
                continue;
            }
            const double yaw = r.body->GetAngle();
            r.body->SetLinearVelocity(b2Vec2(static_cast<float>(r.command.forward_mps * std::cos(yaw)),
                                             static_cast<float>(r.command.forward_mps * std::sin(yaw))));
            r.body->SetAngularVelocity(static_cast<float>(r.command.turn_radps));
            if (!r.gripper) {
                r.command.gripper = GripperAction::None;
                continue;
            }
            const GripperEvents events = r.gripper->step(r.command.gripper);
            r.command.gripper = GripperAction::None;
            if (events.closed_now && r.held_puck < 0) {
                const int p = puck_in_beam(r);
                if (p >= 0) grip(static_cast<int>(i), p);
            }
            if (events.opening_now && r.held_puck >= 0) release(static_cast<int>(i));
        }
    }

    void advance_physics() {
        const int substeps = std::max(1, world.physics_substeps);
        const float dt = static_cast<float>(world.time_step_s / substeps);
        for (int s = 0; s < substeps; ++s) physics.Step(dt, 8, 3);
        for (Robot& r : robots) place_carried(r);
    }

    void update_metric_and_clock() {
        if (!step_deposit_colours.empty()) {
            std::vector<double> gains(step_deposit_colours.size());
            metric.record_step(step_deposit_colours, gains);
            const std::size_t first = deposits.size() - step_deposit_colours.size();
            for (std::size_t k = 0; k < gains.size(); ++k) deposits[first + k].util_gain = gains[k];
            step_deposit_colours.clear();
        }
        ++step;
        // A world without pucks has nothing to finish: it runs to its time limit.
        if (!pucks.empty() && metric.all_home()) end = EndReason::AllPucksHome;
        else if (step >= world.time_limit_steps()) end = EndReason::TimeLimit;
    }

    void sense() {
        refresh_scene();
        sense_robots();
    }

    // The scene as the bodies are now: positions, headings, visibility and the grids.
    void refresh_scene() {
        for (std::size_t i = 0; i < robots.size(); ++i) {
            const Pose2 pose = pose_of(robots[i].body);
            scene.robot_positions[i] = pose.position();
            scene.robot_yaws_rad[i] = pose.yaw_rad;
        }
        for (std::size_t p = 0; p < pucks.size(); ++p) {
            scene.puck_visible[p] = pucks[p].status == PuckStatus::InArena ? 1 : 0;
            scene.puck_positions[p] = position_of(static_cast<int>(p));
        }
        for (std::size_t k = 0; k < objects.size(); ++k) scene.objects[k].pose = pose_of(objects[k].body);
        scene.robot_grid.rebuild(scene.robot_positions, scene.robot_present);
        scene.puck_grid.rebuild(scene.puck_positions, scene.puck_visible);
    }

    // Robots per chunk of the worker pool: fewer would cost more in hand-offs than they save.
    static constexpr int kRobotsPerChunk = 8;

    // Every robot's readings from the scene. A robot's sensing reads the scene and the
    // bodies and writes only its own readings and noise streams, so the robots may be
    // sensed on any threads in any order with the same result.
    void sense_robots() {
        const int n = static_cast<int>(robots.size());
        const bool split = profile != nullptr && pool == nullptr;
        auto sense_range = [this, split](int first, int last) {
            for (int i = first; i < last; ++i) sense_robot(i, split ? &profile_devices : nullptr);
        };
        if (pool) pool->parallel_for(n, kRobotsPerChunk, sense_range);
        else sense_range(0, n);
    }

    DeviceTimes profile_devices;  // the device split of the attached profile (one thread only)

    void sense_robot(int i, DeviceTimes* times) {
        Robot& r = robots[static_cast<std::size_t>(i)];
        const Pose2 pose = pose_of(r.body);
        RobotReadings& out = r.readings;
        using Clock = std::chrono::steady_clock;
        const Clock::time_point t0 = times != nullptr ? Clock::now() : Clock::time_point{};
        out.gps = pose;
        sense_position2d(r, pose, out.position2d);
        if (r.gripper) {
            out.gripper.paddles = r.gripper->paddles();
            out.gripper.lift = r.gripper->lift();
            out.gripper.stored = r.held_puck >= 0 ? 1 : 0;
            out.gripper.break_beam = r.held_puck >= 0 || puck_in_beam(r) >= 0;
        }
        if (times != nullptr) profile->gripper_s += std::chrono::duration<double>(Clock::now() - t0).count();
        sense_devices(r.model->devices, {scene, i, pose, r.model->body.radius_m, nullptr}, r.noise, out, times);
    }

    void sense_position2d(const Robot& r, const Pose2& pose, Position2dData& out) const {
        const Vec2 local = r.start.to_local(pose.position());
        out.odometry = {local.x(), local.y(), wrap_angle(pose.yaw_rad - r.start.yaw_rad)};
        const b2Vec2 v = r.body->GetLinearVelocity();
        const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
        out.vx_mps = c * v.x + s * v.y;
        out.vy_mps = -s * v.x + c * v.y;
        out.va_radps = r.body->GetAngularVelocity();
        const double commanded = std::abs(r.command.forward_mps);
        out.stall = commanded > 0.02 && std::abs(out.vx_mps) < r.model->body.stall_ratio * commanded;
    }

    bool inside_arena(const Pose2& pose, double margin) const {
        return std::isfinite(pose.x_m) && std::isfinite(pose.y_m) && std::isfinite(pose.yaw_rad) &&
               pose.x_m >= margin && pose.x_m <= world.arena.width_m - margin && pose.y_m >= margin &&
               pose.y_m <= world.arena.height_m - margin;
    }
};

}  // namespace troupe
