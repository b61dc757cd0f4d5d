#include "devices/sense_devices.hpp"

#include <algorithm>
#include <chrono>
#include <string>

namespace troupe {

namespace {
Stream* stream_or_null(std::optional<Stream>& s) { return s ? &*s : nullptr; }
SenseContext with_noise(const SenseContext& ctx, Stream* noise) { return {ctx.scene, ctx.self, ctx.body_pose, ctx.body_radius_m, noise}; }
// The model's listed devices (rangers, bumpers, fiducial finders), in DeviceDefs order.
void sense_listed(const DeviceDefs& d, const SenseContext& ctx, DeviceStreams& streams, RobotReadings& out);
}  // namespace

DeviceStreams make_device_streams(const DeviceDefs& d, std::uint64_t seed, const std::string& robot_name) {
    DeviceStreams s;
    if (d.laser && d.laser->noise_sd_m > 0.0) s.laser.emplace(seed, "laser/" + robot_name);
    if (d.blobfinder && d.blobfinder->range_noise_sd_m > 0.0) s.blobfinder.emplace(seed, "camera/" + robot_name);
    s.rangers.resize(d.rangers.size());
    for (std::size_t k = 0; k < d.rangers.size(); ++k)
        if (d.rangers[k].noise_sd_m > 0.0) s.rangers[k].emplace(seed, "ranger" + std::to_string(k) + "/" + robot_name);
    s.fiducials.resize(d.fiducials.size());
    for (std::size_t k = 0; k < d.fiducials.size(); ++k)
        if (d.fiducials[k].noisy()) s.fiducials[k].emplace(seed, "fiducial" + std::to_string(k) + "/" + robot_name);
    return s;
}

void sense_devices(const DeviceDefs& d, const SenseContext& ctx, DeviceStreams& streams, RobotReadings& out,
                   DeviceTimes* times) {
    // Runs sense_kind, adding its time to times->*field when a profile asks.
    auto timed = [times](double DeviceTimes::*field, auto&& sense_kind) {
        if (times == nullptr) return sense_kind();
        const auto t0 = std::chrono::steady_clock::now();
        sense_kind();
        times->*field += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    timed(&DeviceTimes::laser_s, [&] {
        if (d.laser) sense(*d.laser, with_noise(ctx, stream_or_null(streams.laser)), out.laser);
    });
    timed(&DeviceTimes::blobfinder_s, [&] {
        if (d.blobfinder) sense(*d.blobfinder, with_noise(ctx, stream_or_null(streams.blobfinder)), out.blobfinder);
    });
    timed(&DeviceTimes::other_s, [&] { sense_listed(d, ctx, streams, out); });
}

namespace {
void sense_listed(const DeviceDefs& d, const SenseContext& ctx, DeviceStreams& streams, RobotReadings& out) {
    out.devices.rangers.resize(d.rangers.size());
    for (std::size_t k = 0; k < d.rangers.size(); ++k)
        sense(d.rangers[k], with_noise(ctx, stream_or_null(streams.rangers[k])), out.devices.rangers[k]);
    out.devices.bumpers.resize(d.bumpers.size());
    for (std::size_t k = 0; k < d.bumpers.size(); ++k) sense(d.bumpers[k], with_noise(ctx, nullptr), out.devices.bumpers[k]);
    out.devices.fiducials.resize(d.fiducials.size());
    for (std::size_t k = 0; k < d.fiducials.size(); ++k)
        sense(d.fiducials[k], with_noise(ctx, stream_or_null(streams.fiducials[k])), out.devices.fiducials[k]);
}
}  // namespace

double robot_reach_m(const std::vector<RobotModel>& models) {
    double reach = 0.0;
    for (const RobotModel& m : models) {
        if (m.devices.laser) reach = std::max(reach, reach_m(*m.devices.laser));
        for (const RangerDef& r : m.devices.rangers) reach = std::max(reach, reach_m(r));
        for (const BumperDef& b : m.devices.bumpers) reach = std::max(reach, reach_m(b, m.body.radius_m));
        for (const FiducialDef& f : m.devices.fiducials) reach = std::max(reach, reach_m(f));
    }
    return reach;
}

double puck_reach_m(const std::vector<RobotModel>& models) {
    double reach = 0.0;
    for (const RobotModel& m : models) {
        if (m.devices.blobfinder) reach = std::max(reach, reach_m(*m.devices.blobfinder));
        for (const RangerDef& r : m.devices.rangers)
            if (r.sees_pucks) reach = std::max(reach, reach_m(r));
        for (const BumperDef& b : m.devices.bumpers) reach = std::max(reach, reach_m(b, m.body.radius_m));
    }
    return reach;
}

std::vector<DeviceGeometry> device_geometry(const RobotModel& m) {
    std::vector<DeviceGeometry> out;
    if (m.devices.laser) out.push_back({"laser", 0, cones_of(*m.devices.laser)});
    if (m.devices.blobfinder) out.push_back({"blobfinder", 0, cones_of(*m.devices.blobfinder)});
    if (m.devices.gripper) out.push_back({"gripper", 0, cones_of(*m.devices.gripper, m.body.radius_m)});
    for (std::size_t k = 0; k < m.devices.rangers.size(); ++k)
        out.push_back({"ranger", static_cast<int>(k), cones_of(m.devices.rangers[k])});
    for (std::size_t k = 0; k < m.devices.bumpers.size(); ++k)
        out.push_back({"bumper", static_cast<int>(k), cones_of(m.devices.bumpers[k], m.body.radius_m)});
    for (std::size_t k = 0; k < m.devices.fiducials.size(); ++k)
        out.push_back({"fiducial", static_cast<int>(k), cones_of(m.devices.fiducials[k])});
    return out;
}

}  // namespace troupe
