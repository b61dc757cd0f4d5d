// The world file's side of the device table: how each `type:` of a robot
// model's `devices:` list is read into DeviceDefs (devices/device_set.hpp).
// One row per device kind; the study's three read the keys of the world's
// own laser, camera and gripper sections (world_keys.cpp), so a model's laser
// takes exactly the keys, ranges and defaults the default model's does.
#pragma once

#include "strict_yaml.hpp"
#include "world_def.hpp"

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace troupe {

class WorldFileError;

struct DeviceSection {
    std::string_view type;  // the `type:` of a devices entry
    std::string_view what;  // a line for docs/DEVICES.md and errors
    // Reads one entry (a mapping with `type` and `pose`) into the model's devices.
    void (*read)(const StrictYamlReader<WorldFileError>& r, const YAML::Node& n, const std::string& path, DeviceDefs& out);
    // The entry's keys besides type and pose (for only_keys and docs).
    std::vector<std::string> (*keys)();
};

std::span<const DeviceSection> device_sections();
const DeviceSection* find_device_section(std::string_view type);

// Bounds on what a world's models may carry, so that a short file (YAML aliases
// repeat a list for free) cannot ask for gigabytes of beams or a GEOMETRY message
// past LCM's reach: the cones a model's devices draw (a ranger's beams, a
// bumper's segments, one for any other device), per model and over all models.
inline constexpr std::size_t kMaxConesPerModel = 4096;
inline constexpr std::size_t kMaxConesPerWorld = 16384;
std::size_t cone_count(const DeviceDefs& devices);

// A robot_models entry's `devices:` list.
DeviceDefs read_devices(const StrictYamlReader<WorldFileError>& r, const YAML::Node& list, const std::string& path);

}  // namespace troupe
