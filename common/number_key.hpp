// One table per kind of definition for its numeric keys: name, unit, range,
// default and meaning of each, with how to read and set it. Plain data, no
// file format: the simulation core's device models keep their key rows in
// it, and the strict loaders (number_keys.hpp) read files through it.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace troupe {

template <class Def>
struct NumberKey {
    std::string_view path;     // dotted, as in the file: "laser.max_range_m"
    std::string_view unit;     // "m", "s", "deg", "1/s", ... ("" for a count or a ratio)
    double min, max;           // the accepted range, inclusive
    bool integer;
    double (*get)(const Def&);
    void (*set)(Def&, double);
    std::string_view meaning;

    std::string_view section() const {
        const auto dot = path.rfind('.');
        return dot == std::string_view::npos ? std::string_view() : path.substr(0, dot);
    }
    std::string_view key() const {
        const auto dot = path.rfind('.');
        return dot == std::string_view::npos ? path : path.substr(dot + 1);
    }
};

inline std::string number_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// The shortest text that reads back as the same double (for files, command lines and keys).
inline std::string number_text_exact(double v) {
    char buf[40];
    if (v == std::floor(v) && std::abs(v) < 1e15) {  // a whole number as one (2000, not 2e+03)
        std::snprintf(buf, sizeof buf, "%.0f", v);
        return buf;
    }
    for (int digits = 1; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

template <class Def>
std::string range_text(const NumberKey<Def>& k) {
    return number_text(k.min) + " to " + number_text(k.max) + (k.unit.empty() ? "" : " " + std::string(k.unit));
}

// "" when x may be k's value, else why not: out of its range, or a fraction for a whole-number key.
template <class Def>
std::string value_error(const NumberKey<Def>& k, double x) {
    if (!(x >= k.min && x <= k.max)) return "must be from " + range_text(k) + " (got " + number_text(x) + ")";
    if (k.integer && x != std::floor(x)) return "must be a whole number (got " + number_text(x) + ")";
    return "";
}

// The key of that dotted name ("laser.max_range_m") in a table, or nullptr.
template <class Def>
const NumberKey<Def>* find_key(std::span<const NumberKey<Def>> keys, std::string_view path) {
    for (const auto& k : keys)
        if (k.path == path) return &k;
    return nullptr;
}

// The names of a section's keys in the table (for only_keys), after extra ones.
template <class Def>
std::vector<std::string> keys_of(std::span<const NumberKey<Def>> keys, std::string_view section, std::vector<std::string> extra = {}) {
    for (const auto& k : keys)
        if (k.section() == section) extra.emplace_back(k.key());
    return extra;
}

// The table as Markdown rows: | `key` | unit | default | range | meaning |
// (a default that is NaN is shown as "–": the key is required).
template <class Def>
std::string markdown_rows(std::span<const NumberKey<Def>> keys, const Def& defaults) {
    std::string out;
    for (const auto& k : keys)
        out += "| `" + std::string(k.path) + "` | " + std::string(k.unit) + " | " +
               (std::isnan(k.get(defaults)) ? std::string("–") : number_text(k.get(defaults))) + " | " +
               number_text(k.min) + " to " + number_text(k.max) + " | " + std::string(k.meaning) + " |\n";
    return out;
}

}  // namespace troupe
