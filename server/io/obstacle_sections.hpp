// The world file's obstacles, object_kinds, objects and homes sections
// (docs/WORLDS.md "Obstacles, objects and homes"): read into WorldDef with
// every bad input an error naming file, line and key, and bounded so that a
// short file (YAML aliases repeat a list for free) cannot ask for gigabytes.
#pragma once

#include "number_keys.hpp"
#include "strict_yaml.hpp"
#include "world_def.hpp"

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace troupe {

class WorldFileError;

inline constexpr std::size_t kMaxObstacleVertices = 65536;  // over all polygons of a world
inline constexpr std::size_t kMaxPolygonVertices = 256;     // of one polygon
inline constexpr std::size_t kMaxObstacles = 65536;
inline constexpr std::size_t kMaxObjectKinds = 1024;
inline constexpr std::size_t kMaxObjects = 65536;
inline constexpr std::size_t kMaxHomes = 1024;              // besides `home`
inline constexpr double kMinObstacleEdgeM = 0.01;           // shorter edges are a slip (and too fine for Box2D)

// The numeric keys of an object_kinds entry (rows of docs/WORLDS.md's table of keys).
std::span<const NumberKey<ObjectKindDef>> object_kind_keys();

// Reads obstacles, object_kinds, objects and homes from the world file's top level
// (after the arena). object_marks gets each object's node, for check_placement's errors.
void read_obstacle_sections(const StrictYamlReader<WorldFileError>& r, const YAML::Node& root, WorldDef& w,
                            std::vector<YAML::Node>& object_marks);

// A body's footprint for the loader's overlap check: a disc, or a box about a pose.
struct Footprint {
    Vec2 at;
    double radius_m = 0.0;  // disc: its radius; box: half its diagonal
    bool box = false;
    double yaw_rad = 0.0, half_length_m = 0.0, half_width_m = 0.0;
};
Footprint footprint_of(const ObjectKindDef& kind, const Pose2& pose);
bool footprints_overlap(const Footprint& a, const Footprint& b);

}  // namespace troupe
