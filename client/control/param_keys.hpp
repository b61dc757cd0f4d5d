// Every numeric tunable of the controllers: its unit, range, default and
// meaning, and where it goes in ControllerParams: the behaviours' keys (this
// file's table) and then every algorithm's own (its AlgorithmDef's keys). The parameter-file loader
// reads through this table, docs/CONTROLLERS.md's table is printed from it
// (troupe-robot --param-keys; ParamKeys.TheDocsList... keeps them equal), and
// a tuner finds a tunable by its dotted name in it.
#pragma once

#include "number_keys.hpp"
#include "params.hpp"

#include <span>
#include <string>
#include <string_view>

namespace troupe::client {

using ParamKey = NumberKey<ControllerParams>;

// Every key: the behaviours', then each algorithm's in the table's order.
std::span<const ParamKey> param_keys();
// The behaviours' keys only (random_walk.*, collision_avoidance.*, ...).
std::span<const ParamKey> behaviour_param_keys();
// The key of that dotted name ("probabilistic.p_drop.blue"), or nullptr.
const ParamKey* find_param_key(std::string_view path);
// The table's rows for docs/CONTROLLERS.md, with the defaults.
std::string param_keys_markdown();

}  // namespace troupe::client
