// Reading a table of numeric keys (number_key.hpp) from YAML: the strict
// loaders read through it (an out-of-range value is an error naming file,
// line, key and range), the docs' tables are printed from it (and a test
// keeps them equal), and the tuner finds a tunable by its name in it.
#pragma once

#include "number_key.hpp"
#include "strict_yaml.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace troupe {

// Reads every key of the table that belongs to section, from the mapping n.
// Errors name a key by its path in the table, or under where when given
// ("robot_models[0].devices[1]": a section read at another place of the file).
template <class Error, class Def>
void read_number_keys(const StrictYamlReader<Error>& r, const YAML::Node& n, std::string_view section,
                      std::span<const NumberKey<Def>> keys, Def& def, const std::string& where = "") {
    for (const auto& k : keys) {
        if (k.section() != section) continue;
        const std::string key(k.key()), path = where.empty() ? std::string(k.path) : where + "." + key;
        const YAML::Node v = n[key];
        if (!v.IsDefined()) continue;  // null is not the default: as() refuses it
        double x = 0;
        if (k.integer) x = static_cast<double>(r.template as<long long>(v, path));
        else x = r.template as<double>(v, path);
        if (const std::string why = value_error(k, x); !why.empty()) r.fail(v, path, why);
        k.set(def, x);
    }
}

}  // namespace troupe
