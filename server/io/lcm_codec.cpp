#include "lcm_codec.hpp"

#include "devices/sense_devices.hpp"
#include "floor_plan.hpp"
#include "plain_name.hpp"

#include <cmath>
#include <iterator>

#include <troupe_lcm/gripper_cmd_t.hpp>
#include <troupe_lcm/fiducial_item_t.hpp>
#include <troupe_lcm/gripper_data_t.hpp>

namespace troupe {

// The core's enums are mapped to the wire's constants by value: these keep them in step.
namespace {
using GC = troupe_lcm::gripper_cmd_t;
using GD = troupe_lcm::gripper_data_t;
using FI = troupe_lcm::fiducial_item_t;
static_assert(static_cast<int>(FiducialKind::Beacon) == FI::KIND_BEACON && static_cast<int>(FiducialKind::Robot) == FI::KIND_ROBOT);
static_assert(static_cast<int>(GripperAction::None) == GC::NONE && static_cast<int>(GripperAction::Open) == GC::OPEN &&
              static_cast<int>(GripperAction::Close) == GC::CLOSE && static_cast<int>(GripperAction::Lift) == GC::LIFT &&
              static_cast<int>(GripperAction::Lower) == GC::LOWER && static_cast<int>(GripperAction::Stop) == GC::STOP);
static_assert(static_cast<int>(PaddleState::Open) == GD::PADDLES_OPEN &&
              static_cast<int>(PaddleState::Closed) == GD::PADDLES_CLOSED &&
              static_cast<int>(PaddleState::Moving) == GD::PADDLES_MOVING);
static_assert(static_cast<int>(LiftState::Down) == GD::LIFT_DOWN && static_cast<int>(LiftState::Up) == GD::LIFT_UP &&
              static_cast<int>(LiftState::Moving) == GD::LIFT_MOVING);
using WS = troupe_lcm::world_snapshot_t;
static_assert(static_cast<int>(PuckStatus::InArena) == WS::PUCK_IN_ARENA && static_cast<int>(PuckStatus::Carried) == WS::PUCK_CARRIED &&
              static_cast<int>(PuckStatus::Home) == WS::PUCK_HOME && static_cast<int>(PuckStatus::Removed) == WS::PUCK_REMOVED);

using WE = troupe_lcm::world_event_t;
// The wire's event constants, in the order of the core's enums.
constexpr std::int8_t kWireKinds[] = {WE::ROBOT_FAIL, WE::ROBOT_RECOVER, WE::ROBOT_JOIN, WE::PUCK_MOVE, WE::PUCK_ADD, WE::PUCK_REMOVE};
constexpr std::int8_t kWireModes[] = {WE::MODE_STOP, WE::MODE_KILL};
constexpr std::int8_t kWirePucks[] = {WE::PUCKS_ONE, WE::PUCKS_COLOUR, WE::PUCKS_ALL};
constexpr std::int8_t kWirePlacements[] = {WE::TO_POSE, WE::TO_RANDOM, WE::TO_START_LINE};
static_assert(std::size(kWireKinds) == kEventKinds.size());

template <class Enum, std::size_t N>
bool from_wire(const std::int8_t (&table)[N], std::int8_t wire, Enum& out) {
    for (std::size_t i = 0; i < N; ++i)
        if (table[i] == wire) {
            out = static_cast<Enum>(i);
            return true;
        }
    return false;
}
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
        d.color = rgb_of(s);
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

    const auto& rangers = in.devices.rangers;
    out.rangers_count = static_cast<std::int32_t>(rangers.size());
    out.rangers.resize(rangers.size());
    for (std::size_t k = 0; k < rangers.size(); ++k) {
        const RangerData& s = rangers[k];
        troupe_lcm::ranger_data_t& d = out.rangers[k];
        d.fov_rad = static_cast<float>(s.fov_rad);
        d.min_range_m = static_cast<float>(s.min_range_m);
        d.max_range_m = static_cast<float>(s.max_range_m);
        d.count = static_cast<std::int32_t>(s.ranges_m.size());
        d.ranges_m.assign(s.ranges_m.begin(), s.ranges_m.end());
        d.beam_x_m.resize(s.beams.size());
        d.beam_y_m.resize(s.beams.size());
        d.beam_yaw_rad.resize(s.beams.size());
        for (std::size_t i = 0; i < s.beams.size(); ++i) {
            d.beam_x_m[i] = static_cast<float>(s.beams[i].x_m);
            d.beam_y_m[i] = static_cast<float>(s.beams[i].y_m);
            d.beam_yaw_rad[i] = static_cast<float>(deg_to_rad(s.beams[i].yaw_deg));
        }
    }

    const auto& bumpers = in.devices.bumpers;
    out.bumpers_count = static_cast<std::int32_t>(bumpers.size());
    out.bumpers.resize(bumpers.size());
    for (std::size_t k = 0; k < bumpers.size(); ++k) {
        const BumperData& s = bumpers[k];
        troupe_lcm::bumper_data_t& d = out.bumpers[k];
        d.count = static_cast<std::int32_t>(s.segments.size());
        d.pressed.assign(s.pressed.begin(), s.pressed.end());
        d.start_rad.resize(s.segments.size());
        d.end_rad.resize(s.segments.size());
        for (std::size_t i = 0; i < s.segments.size(); ++i) {
            d.start_rad[i] = static_cast<float>(deg_to_rad(s.segments[i].start_deg));
            d.end_rad[i] = static_cast<float>(deg_to_rad(s.segments[i].end_deg));
        }
    }

    out.fiducials_count = static_cast<std::int32_t>(in.devices.fiducials.size());
    out.fiducials.resize(in.devices.fiducials.size());
    for (std::size_t k = 0; k < in.devices.fiducials.size(); ++k) {
        const FiducialData& s = in.devices.fiducials[k];
        troupe_lcm::fiducial_data_t& d = out.fiducials[k];
        d.min_range_m = static_cast<float>(s.min_range_m);
        d.max_range_m = static_cast<float>(s.max_range_m);
        d.fov_rad = static_cast<float>(s.fov_rad);
        d.items_count = static_cast<std::int32_t>(s.items.size());
        d.items.resize(s.items.size());
        for (std::size_t i = 0; i < s.items.size(); ++i)
            d.items[i] = {s.items[i].id, static_cast<std::int8_t>(s.items[i].kind), static_cast<float>(s.items[i].range_m),
                          static_cast<float>(s.items[i].bearing_rad), static_cast<float>(s.items[i].orientation_rad)};
    }
}

std::string_view behaviour_name(const std::string& name) {
    return name.size() <= 32 && is_plain_name(name) ? std::string_view(name) : "(unnamed)";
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

void encode_geometry(const WorldDef& w, troupe_lcm::world_geometry_t& out) {
    out.world = w.name;
    out.time_step_s = w.time_step_s;
    out.time_limit_s = w.time_limit_s;
    out.arena_width_m = w.arena.width_m;
    out.arena_height_m = w.arena.height_m;
    out.walls_count = static_cast<std::int32_t>(w.walls.size());
    out.wall_x0_m.clear();
    out.wall_y0_m.clear();
    out.wall_x1_m.clear();
    out.wall_y1_m.clear();
    for (const WallDef& wall : w.walls) {
        out.wall_x0_m.push_back(static_cast<float>(wall.from.x()));
        out.wall_y0_m.push_back(static_cast<float>(wall.from.y()));
        out.wall_x1_m.push_back(static_cast<float>(wall.to.x()));
        out.wall_y1_m.push_back(static_cast<float>(wall.to.y()));
    }
    out.home_x_min_m = w.home.x_min_m;
    out.home_x_max_m = w.home.x_max_m;
    out.home_y_min_m = w.home.y_min_m;
    out.home_y_max_m = w.home.y_max_m;
    out.robot_radius_m = w.robot_model.radius_m;
    out.puck_radius_m = w.puck_model.radius_m;
    out.laser_samples = w.laser.samples;
    out.laser_fov_rad = deg_to_rad(w.laser.fov_deg);
    out.laser_max_range_m = w.laser.max_range_m;
    out.laser_offset_m = w.laser.offset_m;
    out.camera_fov_rad = deg_to_rad(w.camera.fov_deg);
    out.camera_max_range_m = w.camera.max_range_m;
    out.gripper_reach_m = w.gripper.reach_m;
    out.gripper_width_m = w.gripper.width_m;
    out.robots_count = static_cast<std::int32_t>(w.robots.size());
    out.robot_names.clear();
    for (const RobotDef& r : w.robots) out.robot_names.push_back(r.name);
    out.pucks_count = static_cast<std::int32_t>(w.pucks.size());
    out.puck_colors.clear();
    for (const PuckDef& p : w.pucks) out.puck_colors.push_back(rgb_of(p.colour));

    const std::vector<RobotModel> models = w.models();
    out.models_count = static_cast<std::int32_t>(models.size());
    out.models.clear();
    for (const RobotModel& m : models) {
        troupe_lcm::robot_model_geometry_t g;
        g.name = m.name;
        g.radius_m = m.body.radius_m;
        g.max_speed_mps = m.body.max_speed_mps;
        g.max_turn_rate_dps = m.body.max_turn_rate_dps;
        for (const DeviceGeometry& d : device_geometry(m)) {
            troupe_lcm::device_geometry_t e;
            e.type = d.type;
            e.index = d.index;
            e.cones_count = static_cast<std::int32_t>(d.cones.size());
            for (const DeviceCone& c : d.cones) {
                e.cone_x_m.push_back(static_cast<float>(c.x_m));
                e.cone_y_m.push_back(static_cast<float>(c.y_m));
                e.cone_yaw_rad.push_back(static_cast<float>(c.yaw_rad));
                e.cone_fov_rad.push_back(static_cast<float>(c.fov_rad));
                e.cone_min_range_m.push_back(static_cast<float>(c.min_range_m));
                e.cone_max_range_m.push_back(static_cast<float>(c.max_range_m));
            }
            g.devices.push_back(std::move(e));
        }
        g.devices_count = static_cast<std::int32_t>(g.devices.size());
        out.models.push_back(std::move(g));
    }
    out.robot_models.clear();
    for (const RobotDef& r : w.robots) out.robot_models.push_back(r.model);

    out.beacons_count = static_cast<std::int32_t>(w.beacons.size());
    out.beacon_ids.clear();
    out.beacon_x_m.clear();
    out.beacon_y_m.clear();
    for (const BeaconDef& b : w.beacons) {
        out.beacon_ids.push_back(b.id);
        out.beacon_x_m.push_back(static_cast<float>(b.x_m));
        out.beacon_y_m.push_back(static_cast<float>(b.y_m));
    }

    out.floor_plan_x_min_m.clear();
    out.floor_plan_y_min_m.clear();
    out.floor_plan_x_max_m.clear();
    out.floor_plan_y_max_m.clear();
    if (w.floor_plan) {
        for (const PixelRect& px : merge_occupied(*w.floor_plan)) {
            const RectDef r = world_rect(*w.floor_plan, px);
            out.floor_plan_x_min_m.push_back(static_cast<float>(r.x_min_m));
            out.floor_plan_y_min_m.push_back(static_cast<float>(r.y_min_m));
            out.floor_plan_x_max_m.push_back(static_cast<float>(r.x_max_m));
            out.floor_plan_y_max_m.push_back(static_cast<float>(r.y_max_m));
        }
    }
    out.floor_plan_rects_count = static_cast<std::int32_t>(out.floor_plan_x_min_m.size());
    encode_obstacles_and_objects(w, out);
}

void encode_obstacles_and_objects(const WorldDef& w, troupe_lcm::world_geometry_t& out) {
    out.polygon_vertex_counts.clear();
    out.polygon_x_m.clear();
    out.polygon_y_m.clear();
    out.circle_x_m.clear();
    out.circle_y_m.clear();
    out.circle_radius_m.clear();
    for (const ObstacleDef& o : w.obstacles) {
        if (o.shape == ObstacleDef::Shape::Circle) {
            out.circle_x_m.push_back(static_cast<float>(o.centre.x()));
            out.circle_y_m.push_back(static_cast<float>(o.centre.y()));
            out.circle_radius_m.push_back(static_cast<float>(o.radius_m));
            continue;
        }
        out.polygon_vertex_counts.push_back(static_cast<std::int32_t>(o.vertices.size()));
        for (const Vec2& v : o.vertices) {
            out.polygon_x_m.push_back(static_cast<float>(v.x()));
            out.polygon_y_m.push_back(static_cast<float>(v.y()));
        }
    }
    out.polygons_count = static_cast<std::int32_t>(out.polygon_vertex_counts.size());
    out.polygon_vertices_count = static_cast<std::int32_t>(out.polygon_x_m.size());
    out.circles_count = static_cast<std::int32_t>(out.circle_x_m.size());
    out.object_kinds_count = static_cast<std::int32_t>(w.object_kinds.size());
    out.object_kind_names.clear();
    out.object_kind_shapes.clear();
    out.object_kind_length_m.clear();
    out.object_kind_width_m.clear();
    out.object_kind_colors.clear();
    for (const ObjectKindDef& k : w.object_kinds) {
        const bool box = k.shape == ObjectKindDef::Shape::Box;
        out.object_kind_names.push_back(k.name);
        out.object_kind_shapes.push_back(box ? troupe_lcm::world_geometry_t::OBJECT_BOX : troupe_lcm::world_geometry_t::OBJECT_DISC);
        out.object_kind_length_m.push_back(static_cast<float>(box ? k.length_m : 2 * k.radius_m));
        out.object_kind_width_m.push_back(static_cast<float>(box ? k.width_m : 2 * k.radius_m));
        out.object_kind_colors.push_back(k.colour_rgb ? *k.colour_rgb : -1);
    }
    out.objects_count = static_cast<std::int32_t>(w.objects.size());
    out.object_kinds.clear();
    for (const ObjectDef& o : w.objects) out.object_kinds.push_back(o.kind);
    out.homes_count = static_cast<std::int32_t>(w.homes.size());
    out.homes_x_min_m.clear();
    out.homes_x_max_m.clear();
    out.homes_y_min_m.clear();
    out.homes_y_max_m.clear();
    for (const RectDef& h : w.homes) {
        out.homes_x_min_m.push_back(h.x_min_m);
        out.homes_x_max_m.push_back(h.x_max_m);
        out.homes_y_min_m.push_back(h.y_min_m);
        out.homes_y_max_m.push_back(h.y_max_m);
    }
}

void encode_event(const AppliedEvent& a, std::int64_t trial_id, troupe_lcm::world_event_t& out) {
    const WorldEvent& e = a.event;
    out.header = {trial_id, a.step, e.robot};
    out.kind = kWireKinds[static_cast<int>(e.kind)];
    out.mode = kWireModes[static_cast<int>(e.mode)];
    out.pucks = kWirePucks[static_cast<int>(e.pucks)];
    out.puck = e.puck;
    out.color = rgb_of(e.colour);
    out.to = kWirePlacements[static_cast<int>(e.placement)];
    out.x_m = e.pose.x_m;
    out.y_m = e.pose.y_m;
    out.yaw_rad = e.pose.yaw_rad;
    out.source = e.source;
    out.applied = a.applied;
    out.outcome = a.outcome;
    out.pucks_count = static_cast<std::int32_t>(a.pucks.size());
    out.puck_indices.assign(a.pucks.begin(), a.pucks.end());
    out.model = e.kind == EventKind::RobotJoin ? e.model : "";
}

bool decode_event(const troupe_lcm::world_event_t& in, WorldEvent& out, std::string& why) {
    WorldEvent e;
    e.step = in.header.step;
    e.robot = in.header.robot;
    e.source = "supervisor";
    if (!from_wire(kWireKinds, in.kind, e.kind)) return why = "unknown event kind " + std::to_string(in.kind), false;
    if (!from_wire(kWireModes, in.mode, e.mode)) return why = "unknown fail mode " + std::to_string(in.mode), false;
    if (!from_wire(kWirePucks, in.pucks, e.pucks)) return why = "unknown puck set " + std::to_string(in.pucks), false;
    if (!from_wire(kWirePlacements, in.to, e.placement)) return why = "unknown placement " + std::to_string(in.to), false;
    e.puck = in.puck;
    const auto colour = colour_from_rgb(in.color);
    const bool needs_colour = e.kind == EventKind::PuckAdd || e.pucks == PuckSet::Colour;
    if (needs_colour && !colour) return why = "a colour that is not red, green or blue", false;
    if (colour) e.colour = *colour;
    e.pose = {in.x_m, in.y_m, in.yaw_rad};
    e.model = in.model.empty() ? kDefaultModelName : in.model;
    if (!std::isfinite(e.pose.x_m) || !std::isfinite(e.pose.y_m) || !std::isfinite(e.pose.yaw_rad)) return why = "a pose that is not finite", false;
    const bool about_a_robot = e.kind == EventKind::RobotFail || e.kind == EventKind::RobotRecover || e.kind == EventKind::RobotJoin;
    if (about_a_robot && e.robot.empty()) return why = "no robot named in header.robot", false;
    if (e.placement == Placement::StartLine && e.kind != EventKind::RobotJoin) return why = "only a joining robot goes to the start line", false;
    out = std::move(e);
    return true;
}

void encode_status(const Trial& trial, std::int8_t state, int robots_attached, const std::string& end_reason,
                   troupe_lcm::trial_status_t& out) {
    const Simulation& sim = trial.sim();
    out.header.step = sim.step_index();
    out.header.robot = "";
    out.state = state;
    out.sim_time_s = sim.sim_time_s();
    out.util = sim.metric().util();
    out.util_final = sim.metric().util_final();
    for (Colour c : kColours) {
        out.home[index_of(c)] = sim.metric().home(c);
        out.total[index_of(c)] = sim.metric().total(c);
    }
    out.robots_attached = robots_attached;
    out.robots_total = sim.robot_count();
    out.end_reason = end_reason;
}

int SnapshotEncoder::behaviour_index(const std::string& name) {
    if (name.empty()) return -1;
    for (std::size_t i = 0; i < names_.size(); ++i)
        if (names_[i] == name) return static_cast<int>(i);
    names_.push_back(name);
    return static_cast<int>(names_.size() - 1);
}

void SnapshotEncoder::encode(const Trial& trial, const std::vector<std::uint8_t>& attached, troupe_lcm::world_snapshot_t& out) {
    const Simulation& sim = trial.sim();
    out.sim_time_s = sim.sim_time_s();
    out.state_hash = static_cast<std::int64_t>(sim.state_hash());
    out.util_final = sim.metric().util_final();
    for (Colour c : kColours) out.home[index_of(c)] = sim.metric().home(c);
    const auto n = static_cast<std::size_t>(sim.robot_count());
    out.robots_count = static_cast<std::int32_t>(n);
    out.robot_x_m.resize(n);
    out.robot_y_m.resize(n);
    out.robot_yaw_rad.resize(n);
    out.robot_status.resize(n);
    out.robot_behaviour.resize(n);
    out.robot_carrying.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const int robot = static_cast<int>(i);
        const Pose2 pose = sim.robot_pose(robot);
        out.robot_x_m[i] = static_cast<float>(pose.x_m);
        out.robot_y_m[i] = static_cast<float>(pose.y_m);
        out.robot_yaw_rad[i] = static_cast<float>(pose.yaw_rad);
        out.robot_status[i] = attached[i] ? troupe_lcm::world_snapshot_t::ROBOT_ATTACHED : troupe_lcm::world_snapshot_t::ROBOT_DETACHED;
        out.robot_behaviour[i] = static_cast<std::int8_t>(behaviour_index(trial.behaviour(robot)));
        out.robot_carrying[i] = static_cast<std::int16_t>(sim.held_puck(robot));
    }
    out.behaviours_count = static_cast<std::int32_t>(names_.size());
    out.behaviour_names = names_;
    const auto m = static_cast<std::size_t>(sim.puck_count());
    out.pucks_count = static_cast<std::int32_t>(m);
    out.puck_x_m.resize(m);
    out.puck_y_m.resize(m);
    out.puck_status.resize(m);
    for (std::size_t p = 0; p < m; ++p) {
        const Pose2 pose = sim.puck_pose(static_cast<int>(p));
        out.puck_x_m[p] = static_cast<float>(pose.x_m);
        out.puck_y_m[p] = static_cast<float>(pose.y_m);
        out.puck_status[p] = static_cast<std::int8_t>(sim.puck_status(static_cast<int>(p)));
    }
    const auto k = static_cast<std::size_t>(sim.object_count());
    out.objects_count = static_cast<std::int32_t>(k);
    out.object_x_m.resize(k);
    out.object_y_m.resize(k);
    out.object_yaw_rad.resize(k);
    for (std::size_t o = 0; o < k; ++o) {
        const Pose2 pose = sim.object_pose(static_cast<int>(o));
        out.object_x_m[o] = static_cast<float>(pose.x_m);
        out.object_y_m[o] = static_cast<float>(pose.y_m);
        out.object_yaw_rad[o] = static_cast<float>(pose.yaw_rad);
    }
}

}  // namespace troupe
