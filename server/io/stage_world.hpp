// Turns a Stage world file (the Player/Stage simulator's `.world`) into a
// troupe world: the YAML text of docs/WORLDS.md, for a person to read and
// edit (troupe-import-stage) or for the loader to read at once
// (troupe-server and troupe-run accept a `.world`). What maps to what, and
// what cannot, is in docs/STAGE.md.
//
// What troupe cannot represent is a WorldFileError naming the file, line and
// word ("office.world:12: 'laser_return': ..."); what only draws in Stage, or
// has no counterpart that changes a trial, is a warning "FILE:LINE: warning: ...".
// Nothing is dropped without one or the other.
#pragma once

#include "stage_syntax.hpp"
#include "world_def.hpp"

#include <optional>
#include <string>
#include <vector>

namespace troupe {

struct StageConvertOptions {
    // floor_plan.image is written relative to this folder (the folder of the YAML file written);
    // empty: as an absolute path (a world converted in memory).
    std::string image_base_dir;
    // The home when the Stage world names none: {x_min_m, x_max_m, y_min_m, y_max_m} in troupe's frame.
    std::optional<RectDef> home;
    StageLimits limits;
};

struct StageConversion {
    std::string yaml;                   // the troupe world
    std::vector<std::string> warnings;  // "FILE:LINE: warning: ..."
};

// A path ending in ".world": a Stage world, not a YAML one.
bool is_stage_world_path(const std::string& path);

StageConversion convert_stage_world_file(const std::string& path, const StageConvertOptions& options = {});
// text named name; its includes and bitmap are read relative to base_dir.
StageConversion convert_stage_world_text(const std::string& text, const std::string& name, const std::string& base_dir,
                                         const StageConvertOptions& options = {});

// The Stage world converted in memory and loaded; its warnings go to stderr (once per path in a process).
WorldDef load_stage_world_file(const std::string& path);
// The YAML text of a Stage world (warnings to stderr, as above), for callers that edit the YAML first.
std::string stage_world_yaml(const std::string& path);

}  // namespace troupe
