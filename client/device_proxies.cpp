#include "device_proxies.hpp"

#include <troupe_lcm/fiducial_item_t.hpp>
#include <troupe_lcm/gripper_data_t.hpp>
#include <troupe_lcm/robot_data_t.hpp>

#include <algorithm>

namespace troupe::client {

std::optional<PuckColour> puck_colour_of(std::int32_t rgb) {
    switch (rgb) {
        case 0xFF0000: return PuckColour::Red;
        case 0x00FF00: return PuckColour::Green;
        case 0x0000FF: return PuckColour::Blue;
        default: return std::nullopt;
    }
}

std::int32_t rgb_of(PuckColour c) {
    constexpr std::int32_t rgb[] = {0xFF0000, 0x00FF00, 0x0000FF};
    return rgb[static_cast<int>(c)];
}

const char* name_of(PuckColour c) {
    constexpr const char* names[] = {"red", "green", "blue"};
    return names[static_cast<int>(c)];
}

Readings readings_from(const troupe_lcm::robot_data_t& msg) {
    using G = troupe_lcm::gripper_data_t;
    Readings r;
    r.step = msg.header.step;
    r.laser.min_angle_rad = msg.laser.min_angle_rad;
    r.laser.resolution_rad = msg.laser.resolution_rad;
    r.laser.max_range_m = msg.laser.max_range_m;
    r.laser.ranges_m = msg.laser.ranges_m;
    for (const auto& b : msg.blobfinder.blobs)
        if (const auto c = puck_colour_of(b.color)) r.blobs.push_back({*c, b.range_m, b.bearing_rad, b.area, b.x});
    std::stable_sort(r.blobs.begin(), r.blobs.end(), [](const BlobProxy& a, const BlobProxy& b) { return a.range_m < b.range_m; });
    r.gps = {msg.gps.x_m, msg.gps.y_m, msg.gps.heading_rad};
    r.gripper.paddles_open = msg.gripper.paddles == G::PADDLES_OPEN;
    r.gripper.paddles_closed = msg.gripper.paddles == G::PADDLES_CLOSED;
    r.gripper.lift_down = msg.gripper.lift == G::LIFT_DOWN;
    r.gripper.lift_up = msg.gripper.lift == G::LIFT_UP;
    r.gripper.break_beam = (msg.gripper.beams & 1) != 0;
    r.gripper.stored = msg.gripper.stored;
    r.odometry_speed_mps = msg.position2d.vx_mps;
    r.stall = msg.position2d.stall;
    for (const auto& m : msg.rangers) {
        RangerProxy g{m.fov_rad, m.min_range_m, m.max_range_m, {}, m.ranges_m};
        for (std::size_t b = 0; b < m.ranges_m.size(); ++b) g.beams.push_back({m.beam_x_m[b], m.beam_y_m[b], m.beam_yaw_rad[b]});
        r.rangers.push_back(std::move(g));
    }
    for (const auto& m : msg.bumpers) {
        BumperProxy g;
        for (std::size_t i = 0; i < m.pressed.size(); ++i) g.segments.push_back({m.start_rad[i], m.end_rad[i], m.pressed[i] != 0});
        r.bumpers.push_back(std::move(g));
    }
    for (const auto& f : msg.fiducials) {
        FiducialProxy p{f.min_range_m, f.max_range_m, f.fov_rad, {}};
        for (const auto& it : f.items)
            p.items.push_back({it.id, it.kind == troupe_lcm::fiducial_item_t::KIND_ROBOT, it.range_m, it.bearing_rad, it.orientation_rad});
        r.fiducials.push_back(std::move(p));
    }
    return r;
}

}  // namespace troupe::client
