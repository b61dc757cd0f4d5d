// A strict reader of YAML configuration files (world files, controller
// parameter files): every key must be known, every value of the right type,
// and every error names the file, line, column and dotted key. A key given
// as null (`~`, or nothing after the colon) is an error too, never a silent
// default: leave the key out to take its default.
#pragma once

#include "input_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace troupe {

// Reads one file, remembering its name so every error can say where it is.
template <class Error>
class StrictYamlReader {
public:
    explicit StrictYamlReader(std::string file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& problem) const {
        std::ostringstream msg;
        msg << file_;
        if (node.IsDefined() && node.Mark().line >= 0) msg << ':' << node.Mark().line + 1 << ':' << node.Mark().column + 1;
        msg << ": " << key << ": " << problem;
        throw Error(msg.str());
    }

    void only_keys(const YAML::Node& map, const std::string& path, std::initializer_list<const char*> allowed) const {
        only_keys(map, path, std::vector<std::string>(allowed.begin(), allowed.end()));
    }
    void only_keys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& allowed) const {
        if (!map.IsMap()) fail(map, path, "must be a mapping");
        for (const auto& kv : map) {
            if (!kv.first.IsScalar()) fail(kv.first, path.empty() ? "(top level)" : path, "a key must be a plain name");
            const std::string key = kv.first.Scalar();
            bool known = false;
            std::string list;
            for (const std::string& a : allowed) {
                known = known || key == a;
                list += list.empty() ? a : ", " + a;
            }
            if (!known) fail(kv.first, join(path, key), "unknown key (expected one of: " + list + ")");
        }
    }

    template <class T>
    T get(const YAML::Node& map, const std::string& path, const char* key, T fallback) const {
        const YAML::Node v = map[key];
        if (!v.IsDefined()) return fallback;
        return as<T>(v, join(path, key));
    }

    // Fails when v is null: a key written with no value does not mean its default.
    void not_null(const YAML::Node& v, const std::string& path) const {
        if (v.IsDefined() && v.IsNull()) fail(v, path, "has no value (null); give one, or leave the key out for its default");
    }

    template <class T>
    T as(const YAML::Node& v, const std::string& path) const {
        not_null(v, path);
        if (!v.IsScalar()) fail(v, path, std::string("must be ") + type_name<T>());
        try {
            T out = v.as<T>();
            if constexpr (std::is_floating_point_v<T>)
                if (!std::isfinite(out)) fail(v, path, "must be a finite number");
            return out;
        } catch (const YAML::Exception&) {
            fail(v, path, std::string("must be ") + type_name<T>() + " (got '" + v.Scalar() + "')");
        }
    }

    double positive(const YAML::Node& map, const std::string& path, const char* key, double fallback) const {
        const double v = get<double>(map, path, key, fallback);
        if (!(v > 0.0)) fail(map[key], join(path, key), "must be > 0 (got " + num(v) + ")");
        return v;
    }

    double non_negative(const YAML::Node& map, const std::string& path, const char* key, double fallback) const {
        const double v = get<double>(map, path, key, fallback);
        if (v < 0.0) fail(map[key], join(path, key), "must be >= 0 (got " + num(v) + ")");
        return v;
    }

    int positive_int(const YAML::Node& map, const std::string& path, const char* key, int fallback) const {
        const int v = get<int>(map, path, key, fallback);
        if (v <= 0) fail(map[key], join(path, key), "must be > 0 (got " + std::to_string(v) + ")");
        return v;
    }

    std::pair<double, double> point(const YAML::Node& v, const std::string& path) const {
        if (!v.IsSequence() || v.size() != 2) fail(v, path, "must be a pair [x_m, y_m]");
        return {as<double>(v[0], path + "[0]"), as<double>(v[1], path + "[1]")};
    }

    static std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
    static std::string num(double v) {
        std::ostringstream s;
        s << v;
        return s.str();
    }

private:
    template <class T>
    static const char* type_name() {
        if constexpr (std::is_same_v<T, bool>) return "true or false";
        else if constexpr (std::is_integral_v<T>) return "an integer";
        else if constexpr (std::is_floating_point_v<T>) return "a number";
        else return "a string";
    }
    std::string file_;
};

// Parses YAML text, turning a syntax error into Error("name:line:col: not valid YAML: ...").
template <class Error>
YAML::Node parse_strict_yaml(const std::string& text, const std::string& name) {
    try {
        return YAML::Load(text);
    } catch (const YAML::ParserException& e) {
        throw Error(name + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                    ": not valid YAML: " + e.msg);
    }
}

// Runs a loader, turning any YAML exception it did not foresee into
// Error("name:line:col: ..."): a loader fails with a message, never a crash.
template <class Error, class F>
auto guard_yaml(const std::string& name, F&& load) -> decltype(load()) {
    try {
        return load();
    } catch (const YAML::Exception& e) {
        throw Error(name + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " + e.msg);
    }
}

// The whole file as text (a regular file of at most kMaxTextFileBytes), or
// Error("the <what> 'path' is a FIFO, not a regular file"), "... cannot open: ...", ...
template <class Error>
std::string read_config_file(const std::string& path, const std::string& what) {
    try {
        return read_input_file(path, kMaxTextFileBytes, "the " + what);
    } catch (const InputFileError& e) {
        throw Error(e.what());
    }
}

// The file read as read_config_file reads it, then parsed as parse_strict_yaml parses it
// (for a loader that edits the YAML before the strict reader sees it).
template <class Error>
YAML::Node load_config_file(const std::string& path, const std::string& what) {
    return parse_strict_yaml<Error>(read_config_file<Error>(path, what), path);
}

}  // namespace troupe
