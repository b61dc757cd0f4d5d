// A robot's devices, sensed in one place: the model's laser, blobfinder and
// gripper state, then its listed devices in DeviceDefs order. The Simulation
// calls it once per robot per step; each device sees only the SensorScene.
#pragma once

#include "readings.hpp"
#include "world_def.hpp"

#include <optional>
#include <string>
#include <vector>

namespace troupe {

// Each device's own noise stream, named "<kind><index>/<robot>" (the study's
// laser and camera keep "laser/<robot>" and "camera/<robot>"), made only for a
// device with noise, so adding a noiseless device draws nothing new.
struct DeviceStreams {
    std::optional<Stream> laser;
    std::optional<Stream> blobfinder;
    std::vector<std::optional<Stream>> rangers;  // one per ranger; empty without noise
    std::vector<std::optional<Stream>> fiducials;
};

DeviceStreams make_device_streams(const DeviceDefs& devices, std::uint64_t seed, const std::string& robot_name);

// Seconds spent per kind of device, added to when sense_devices is given one (a profile).
struct DeviceTimes {
    double laser_s = 0.0;
    double blobfinder_s = 0.0;
    double other_s = 0.0;  // rangers, bumpers, fiducial finders
};

// Everything but the gripper's state, which the Simulation owns (it moves pucks).
void sense_devices(const DeviceDefs& devices, const SenseContext& ctx, DeviceStreams& streams, RobotReadings& out,
                   DeviceTimes* times = nullptr);

// How far any device of these models sees robots, and pucks (the scene's grid cells follow them).
double robot_reach_m(const std::vector<RobotModel>& models);
double puck_reach_m(const std::vector<RobotModel>& models);

// Every device of the model as the viewer's cones, with its kind's type name, in table order.
struct DeviceGeometry {
    std::string type;  // kDeviceTypes
    int index = 0;     // which of the model's devices of that type
    std::vector<DeviceCone> cones;
};
std::vector<DeviceGeometry> device_geometry(const RobotModel& model);

}  // namespace troupe
