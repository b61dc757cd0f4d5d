// The one table of device kinds in the core: what a robot model may carry,
// and what each robot's readings hold for them. The three the study's robot
// has (laser, blobfinder, gripper) are one each and have fields of their own
// in RobotReadings and robot_data_t; the others come in lists, so a model may
// carry two of a kind (a front and a rear ranger). Adding a device kind:
// its file here, one member in DeviceDefs and in DeviceReadings, one line in
// sense_devices (devices/sense_devices.cpp); its codec, loader row, proxies and
// drawing have one row each in their own layers (docs/ARCHITECTURE.md).
#pragma once

#include "devices/blobfinder.hpp"
#include "devices/bumper.hpp"
#include "devices/fiducial.hpp"
#include "devices/gripper.hpp"
#include "devices/laser.hpp"
#include "devices/ranger.hpp"

#include <optional>
#include <string_view>
#include <vector>

namespace troupe {

// A model's devices, by kind. position2d and gps are the body's own: every robot has them.
struct DeviceDefs {
    std::optional<LaserDef> laser;
    std::optional<CameraDef> blobfinder;
    std::optional<GripperDef> gripper;
    std::vector<RangerDef> rangers;
    std::vector<BumperDef> bumpers;
    std::vector<FiducialDef> fiducials;
};

// What a robot's listed devices measured (one entry per device of the model, in its order).
struct DeviceReadings {
    std::vector<RangerData> rangers;
    std::vector<BumperData> bumpers;
    std::vector<FiducialData> fiducials;
};

// The world file's `type:` of each kind, in the table's order.
inline constexpr std::string_view kDeviceTypes[] = {"laser", "blobfinder", "gripper", "ranger", "bumper", "fiducial"};

}  // namespace troupe
