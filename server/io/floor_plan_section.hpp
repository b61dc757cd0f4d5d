// The world file's `floor_plan:` section (docs/WORLDS.md "Floor plans"):
// image, size_m, origin_m, threshold. Reads the image (floor_plan_image.hpp)
// relative to the world file's folder and checks every key, so a bad plan is
// an error naming the file, line and key.
#pragma once

#include "strict_yaml.hpp"
#include "world_def.hpp"

#include <cstddef>
#include <string>

namespace troupe {

class WorldFileError;

inline constexpr double kMinPlanPixelM = 0.005;   // a pixel's side at least this (Box2D's linear slop), metres
inline constexpr std::size_t kMaxPlanRects = 65536;  // merged rectangles (16 bytes each in every GEOMETRY message)
inline constexpr double kMaxPlanSizeM = 1000.0;  // size_m and |origin_m| at most this (an arena's largest side), metres

// world_path: the world file's path (or the name given in its place); the image is relative to its folder.
FloorPlanDef read_floor_plan(const StrictYamlReader<WorldFileError>& r, const YAML::Node& n, const std::string& world_path);

}  // namespace troupe
