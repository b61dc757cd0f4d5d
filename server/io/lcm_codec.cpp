#include "lcm_codec.hpp"

#include <troupe_lcm/gripper_cmd_t.hpp>
#include <troupe_lcm/gripper_data_t.hpp>

namespace troupe {

// The core's enums are mapped to the wire's constants by value: these keep them in step.
namespace {
using GC = troupe_lcm::gripper_cmd_t;
using GD = troupe_lcm::gripper_data_t;
static_assert(static_cast<int>(GripperAction::None) == GC::NONE && static_cast<int>(GripperAction::Open) == GC::OPEN &&
              static_cast<int>(GripperAction::Close) == GC::CLOSE && static_cast<int>(GripperAction::Lift) == GC::LIFT &&
              static_cast<int>(GripperAction::Lower) == GC::LOWER && static_cast<int>(GripperAction::Stop) == GC::STOP);
static_assert(static_cast<int>(PaddleState::Open) == GD::PADDLES_OPEN &&
              static_cast<int>(PaddleState::Closed) == GD::PADDLES_CLOSED &&
              static_cast<int>(PaddleState::Moving) == GD::PADDLES_MOVING);
static_assert(static_cast<int>(LiftState::Down) == GD::LIFT_DOWN && static_cast<int>(LiftState::Up) == GD::LIFT_UP &&
              static_cast<int>(LiftState::Moving) == GD::LIFT_MOVING);
// object_pose_t.status for pucks: 0 in the arena, 1 carried, 2 home.
static_assert(static_cast<int>(PuckStatus::InArena) == 0 && static_cast<int>(PuckStatus::Carried) == 1 &&
              static_cast<int>(PuckStatus::Home) == 2);
}  // namespace

void encode_readings(const RobotReadings& in, troupe_lcm::robot_data_t& out) {
    auto& p = out.position2d;
    p.px_m = in.position2d.odometry.x_m;
    p.py_m = in.position2d.odometry.y_m;
    p.pa_rad = in.position2d.odometry.yaw_rad;
    p.vx_mps = in.position2d.vx_mps;
    p.vy_mps = in.position2d.vy_mps;
    p.va_radps = in.position2d.va_radps;
    p.stall = in.position2d.stall;

    auto& l = out.laser;
    l.count = static_cast<std::int32_t>(in.laser.ranges_m.size());
    l.min_angle_rad = static_cast<float>(in.laser.min_angle_rad);
    l.resolution_rad = static_cast<float>(in.laser.resolution_rad);
    l.max_angle_rad = static_cast<float>(in.laser.min_angle_rad + in.laser.resolution_rad * (l.count - 1));
    l.max_range_m = static_cast<float>(in.laser.max_range_m);
    l.ranges_m.assign(in.laser.ranges_m.begin(), in.laser.ranges_m.end());

    auto& b = out.blobfinder;
    b.width = in.blobfinder.width_px;
    b.height = in.blobfinder.height_px;
    b.blobs_count = static_cast<std::int32_t>(in.blobfinder.blobs.size());
    b.blobs.resize(in.blobfinder.blobs.size());
    for (std::size_t i = 0; i < in.blobfinder.blobs.size(); ++i) {
        const Blob& s = in.blobfinder.blobs[i];
        troupe_lcm::blobfinder_blob_t& d = b.blobs[i];
        d.id = static_cast<std::int32_t>(i);
        d.color = rgb_of(s.colour);
        d.area = s.area_px;
        d.x = s.x_px;
        d.y = s.y_px;
        d.left = s.left_px;
        d.right = s.right_px;
        d.top = s.top_px;
        d.bottom = s.bottom_px;
        d.range_m = static_cast<float>(s.range_m);
        d.bearing_rad = static_cast<float>(s.bearing_rad);
    }

    out.gps.x_m = in.gps.x_m;
    out.gps.y_m = in.gps.y_m;
    out.gps.heading_rad = in.gps.yaw_rad;

    out.gripper.paddles = static_cast<std::int8_t>(in.gripper.paddles);
    out.gripper.lift = static_cast<std::int8_t>(in.gripper.lift);
    out.gripper.beams = in.gripper.break_beam ? 1 : 0;
    out.gripper.stored = in.gripper.stored;
}

RobotCommand decode_command(const troupe_lcm::robot_cmd_t& in) {
    RobotCommand c;
    c.forward_mps = in.position2d.vx_mps;
    c.turn_radps = in.position2d.va_radps;
    const int action = in.gripper.action;
    c.gripper = action >= 0 && action <= static_cast<int>(GripperAction::Stop) ? static_cast<GripperAction>(action)
                                                                               : static_cast<GripperAction>(255);
    return c;
}

void encode_snapshot(const Simulation& sim, const std::vector<std::uint8_t>& attached, troupe_lcm::world_snapshot_t& out) {
    out.arena_width_m = sim.world().arena.width_m;
    out.arena_height_m = sim.world().arena.height_m;
    out.robots_count = sim.robot_count();
    out.robots.resize(static_cast<std::size_t>(sim.robot_count()));
    for (int i = 0; i < sim.robot_count(); ++i) {
        auto& o = out.robots[static_cast<std::size_t>(i)];
        const Pose2 pose = sim.robot_pose(i);
        o.name = sim.world().robots[static_cast<std::size_t>(i)].name;
        o.color = 0;
        o.x_m = pose.x_m;
        o.y_m = pose.y_m;
        o.yaw_rad = pose.yaw_rad;
        o.status = attached[static_cast<std::size_t>(i)] ? 1 : 0;
    }
    out.pucks_count = sim.puck_count();
    out.pucks.resize(static_cast<std::size_t>(sim.puck_count()));
    for (int i = 0; i < sim.puck_count(); ++i) {
        auto& o = out.pucks[static_cast<std::size_t>(i)];
        const Pose2 pose = sim.puck_pose(i);
        o.name = "puck:" + std::to_string(i);
        o.color = rgb_of(sim.puck_colour(i));
        o.x_m = pose.x_m;
        o.y_m = pose.y_m;
        o.yaw_rad = 0.0;
        o.status = static_cast<std::int8_t>(sim.puck_status(i));
    }
}

}  // namespace troupe
