// Every numeric key of a world file: its unit, range, default and meaning,
// and where it goes in WorldDef. The loader reads through this table and
// docs/WORLDS.md's table of keys is printed from it (troupe-server
// --world-keys; WorldKeys.TheDocsListEveryKeyAsTheTableHasIt keeps them equal).
#pragma once

#include "number_keys.hpp"
#include "world_def.hpp"

#include <span>
#include <string>
#include <string_view>

namespace troupe {

using WorldKey = NumberKey<WorldDef>;

std::span<const WorldKey> world_number_keys();
// The key of that dotted name ("laser.max_range_m"), or nullptr.
const WorldKey* find_world_key(std::string_view path);

// The table's rows for docs/WORLDS.md, with the defaults of WorldDef.
std::string world_keys_markdown();

}  // namespace troupe
