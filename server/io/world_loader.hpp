// Loads a YAML world file (schema: docs/WORLDS.md) into a WorldDef.
//
// Strict: an unknown key, a value of the wrong type, a non-positive size, a
// body outside the arena or overlapping another, a home region outside the
// arena or a negative puck count is an error. The message names the file, the
// line and column, and the key: "env1.yaml:12:5: pucks.counts.red: must be >= 0 (got -1)".
#pragma once

#include "world_def.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>

namespace troupe {

class WorldFileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

inline constexpr std::size_t kMaxWorldNameBytes = 256;  // the world's `name:` (sent in every GEOMETRY)

// A regular file of at most kMaxTextFileBytes (common/input_file.hpp): a FIFO or a device is an error at once.
WorldDef load_world_file(const std::string& path);
// name is used in messages in place of a path.
WorldDef load_world_text(const std::string& yaml_text, const std::string& name);

}  // namespace troupe
