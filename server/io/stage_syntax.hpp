// Reads the syntax of Stage's world files (the Player/Stage simulator) into a
// tree of entities, with includes read and defines expanded: what the file
// says, not yet what it means (server/io/stage_world.cpp turns the tree into a
// troupe world; docs/STAGE.md).
//
// The language: `# comments`, words, numbers, "strings", tuples `[ ... ]`,
// properties `word value`, entities `word ( ... )`, `include "file"` (relative
// to the world file's folder, also in an included file, as Stage reads it) and `define NAME PARENT ( ... )`: an entity
// `NAME ( ... )` is its parent's entity with the define's properties and
// children, then its own on top (a later property of the same name wins).
// Every property and entity remembers the file and line it was written on.
//
// Bounded: the bytes of all files, the include depth, the number of tokens,
// entities and define levels; a cycle of includes or defines, a missing file,
// an unterminated string, tuple or block is a StageSyntaxError
// "FILE:LINE: word: what", never a crash or a hang.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace troupe {

class StageSyntaxError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct StageLimits {
    std::size_t max_total_bytes = std::size_t{64} << 20;  // all files read, includes too
    int max_include_depth = 16;
    std::size_t max_files = 256;
    std::size_t max_tokens = 4'000'000;
    std::size_t max_entities = 200'000;  // after defines are expanded
    int max_define_depth = 64;
    std::size_t max_token_chars = 4096;
    bool allow_includes = true;  // false: an include is an error (text given without a folder)
};

struct StageWhere {
    std::string file;
    int line = 0;
    std::string at() const { return file + ":" + std::to_string(line); }
};

struct StageValue {
    bool is_string = false;
    std::string text;    // as written (a string without its quotes)
    double number = 0;   // when !is_string
};

struct StageProperty {
    std::string name;
    std::vector<StageValue> values;  // one for `name value`, any number for a tuple
    bool tuple = false;
    StageWhere where;
};

struct StageEntity {
    std::string type;                  // what it is after defines: position, model, ranger, sensor, ...
    std::vector<std::string> defines;  // the define chain, the one written first: {"pioneer2dx", "pioneer2dx_base", ...}
    StageWhere where;                  // where this entity is written
    std::vector<StageProperty> properties;  // one per name: a later one replaced an earlier one in place
    std::vector<StageEntity> children;

    const StageProperty* find(const std::string& name) const;
    bool is_a(const std::string& define_or_type) const;  // its type or any define of its chain
    std::string kind() const { return defines.empty() ? type : defines.front(); }
};

struct StageDocument {
    StageEntity world;  // type "world": the global properties, and the top-level entities as children
    std::vector<std::string> warnings;  // "FILE:LINE: ..." (a file included twice)
};

// path's text, its includes read relative to its folder.
StageDocument parse_stage_file(const std::string& path, const StageLimits& limits = {});
// text named name; includes are read relative to base_dir (when limits.allow_includes).
StageDocument parse_stage_text(const std::string& text, const std::string& name, const std::string& base_dir,
                               const StageLimits& limits = {});

}  // namespace troupe
