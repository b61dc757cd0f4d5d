#include "stage_world.hpp"

#include "plain_name.hpp"
#include "stage_colours.hpp"
#include "world_loader.hpp"

#include <algorithm>
#include <cctype>
#include <functional>
#include <tuple>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

namespace troupe {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
double rad(double deg) { return deg * kPi / 180.0; }

// A pose in a plane: metres and degrees, as Stage writes them ([x y z a]: z is dropped).
struct Pose {
    double x = 0, y = 0, a_deg = 0;
};

Pose compose(const Pose& parent, const Pose& child) {
    const double c = std::cos(rad(parent.a_deg)), s = std::sin(rad(parent.a_deg));
    return {parent.x + c * child.x - s * child.y, parent.y + s * child.x + c * child.y, parent.a_deg + child.a_deg};
}

std::string num(double v) {
    if (std::abs(v) < 1e-12) v = 0.0;
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

std::string yaml_quoted(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u == 0x7F) {  // a control character is escaped; YAML takes none as it stands
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02X", u);
            out += buf;
            continue;
        }
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

std::string hex_colour(std::uint32_t v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%06X", v);
    return buf;
}

// What a model becomes: decides which properties it reads, warns of or refuses.
enum class Role { World, Window, Floorplan, Home, Obstacle, Inert, Puck, Object, Robot, Part, Ranger, Sensor, Blobfinder, Fiducial, Gripper, Block };

const char* role_name(Role r) {
    switch (r) {
    case Role::World: return "world";
    case Role::Window: return "window";
    case Role::Floorplan: return "floor plan";
    case Role::Home: return "home";
    case Role::Obstacle: return "static obstacle";
    case Role::Inert: return "model that blocks nothing";
    case Role::Puck: return "puck";
    case Role::Object: return "movable object";
    case Role::Robot: return "position robot";
    case Role::Part: return "part of a robot";
    case Role::Ranger: return "ranger";
    case Role::Sensor: return "ranger sensor";
    case Role::Blobfinder: return "blobfinder";
    case Role::Fiducial: return "fiducial finder";
    case Role::Gripper: return "gripper";
    case Role::Block: return "block";
    }
    return "model";
}

bool is_model_role(Role r) {
    return r == Role::Floorplan || r == Role::Home || r == Role::Obstacle || r == Role::Inert || r == Role::Puck ||
           r == Role::Object || r == Role::Robot || r == Role::Part;
}

// Properties that only draw in Stage's window, or are Stage's own bookkeeping: a warning, never an error.
std::optional<std::string> no_effect(const std::string& name) {
    static const std::map<std::string, std::string> why = {
        {"gui_nose", "draws only"}, {"gui_grid", "draws only"}, {"gui_outline", "draws only"}, {"gui_move", "draws only"},
        {"gui_boundary", "draws only"}, {"trail_length", "draws only"}, {"trail_interval", "draws only"}, {"say", "draws only"},
        {"debug", "Stage's own debugging"}, {"alwayson", "troupe senses every device every step"},
        {"update_interval", "troupe senses every device every step"}, {"event_queue", "Stage's own threading"},
        {"stack_children", "Stage's own stacking of models"}, {"map_resolution", "Stage's own raster"},
        {"fiducial_key", "troupe's fiducial finders read every id"},
        {"ctrl", "a Stage controller plugin: troupe's robots run troupe-robot's algorithms (docs/CONTROLLERS.md)"},
        {"watts", "troupe has no energy model"}, {"joules", "troupe has no energy model"}, {"kjoules", "troupe has no energy model"},
        {"joules_capacity", "troupe has no energy model"}, {"kjoules_capacity", "troupe has no energy model"},
        {"give_watts", "troupe has no energy model"}, {"take_watts", "troupe has no energy model"},
        {"noblocks", "troupe gives every model its outline from size or blocks"},
    };
    const auto it = why.find(name);
    if (it == why.end()) return std::nullopt;
    return it->second;
}

// Stage 3 properties a Stage 4 world no longer has: an error with the way to write it now.
std::optional<std::string> stage3(const std::string& name) {
    if (name == "laser_return") return "is Stage 3's; Stage 4 (and troupe) read ranger_return";
    if (name == "scount" || name.rfind("spose", 0) == 0 || name == "sview" || name == "ssize")
        return "is Stage 3's ranger syntax; write Stage 4's ranger( sensor( pose [...] range [min max] fov F samples N ) )";
    if (name == "range_max" || name == "samples" || name == "range_min") return "belongs in a ranger's sensor( ... )";
    return std::nullopt;
}

const std::set<std::string>& used_properties(Role role) {
    static const std::set<std::string> model_common = {"name", "pose", "size", "origin", "color", "color_rgba", "obstacle_return",
                                                       "gripper_return", "fiducial_return", "blob_return", "ranger_return", "mass"};
    static const std::map<Role, std::set<std::string>> extra = {
        {Role::World, {"name", "interval_sim", "quit_time"}},
        {Role::Floorplan, {"bitmap", "boundary"}},
        {Role::Object, {"friction"}},
        {Role::Robot, {"drive", "localization", "localization_origin", "odom_error", "velocity_bounds"}},
        {Role::Ranger, {"pose"}},
        {Role::Sensor, {"pose", "range", "fov", "samples", "noise"}},
        {Role::Blobfinder, {"pose", "range", "fov", "pan", "image", "colors_count", "colors"}},
        {Role::Fiducial, {"pose", "range_min", "range_max", "range_max_id", "fov"}},
        {Role::Gripper, {"pose"}},
        {Role::Block, {"points", "z"}},
    };
    static std::map<Role, std::set<std::string>> all;
    static std::mutex m;
    std::lock_guard<std::mutex> lock(m);
    auto [it, fresh] = all.try_emplace(role);
    if (fresh) {
        if (is_model_role(role)) it->second = model_common;
        if (const auto e = extra.find(role); e != extra.end()) it->second.insert(e->second.begin(), e->second.end());
    }
    return it->second;
}

// Role-specific: read, but with no counterpart in troupe.
std::optional<std::string> role_warning(Role role, const std::string& name) {
    const bool device = role == Role::Ranger || role == Role::Sensor || role == Role::Blobfinder || role == Role::Fiducial || role == Role::Gripper;
    if (device && (name == "size" || name == "color" || name == "color_rgba"))
        return "draws only (a device has no body in troupe)";
    if (role == Role::Block && (name == "color" || name == "color_rgba")) return "draws only";
    if (role == Role::Robot) {
        if (name == "acceleration_bounds") return "troupe's robots reach a commanded speed within a step (no acceleration limit)";
        if (name == "wheelbase") return "troupe's differential drive takes speed and turn rate, not wheel speeds";
        if (name == "velocity") return "troupe's robots start at rest";
    }
    if (role == Role::Fiducial && name == "ignore_zloc") return "troupe is flat: heights never hide a target";
    if (role == Role::Gripper && (name == "paddle_size" || name == "paddle_state" || name == "autosnatch"))
        return "troupe's gripper has the world's gripper keys (docs/DEVICES.md); its paddles start open and up";
    if (role == Role::World) {
        if (name == "resolution") return "Stage's raster; troupe's floor plan uses the bitmap's own pixels";
        if (name == "speedup" || name == "interval_real" || name == "paused")
            return "troupe's pace is troupe-server's --realtime option (as fast as it can by default)";
        if (name == "threads") return "Stage's own threading";
        if (name == "show_clock" || name == "show_clock_interval") return "draws only";
    }
    return std::nullopt;
}

// One model found in the tree, with its pose in Stage's world frame.
struct Placed {
    const StageEntity* e;
    Pose world;  // its pose (the model's own frame)
    Role role;
};

class Converter {
public:
    Converter(const StageDocument& doc, const std::string& world_path, const std::string& base_dir, const StageConvertOptions& options)
        : doc_(doc), world_path_(world_path), base_dir_(base_dir), options_(options) {
        out_.warnings = doc.warnings;
    }

    StageConversion run() {
        check_properties(doc_.world, Role::World);
        for (const StageEntity& e : doc_.world.children) walk(e, Pose{}, false);
        if (!floorplan_)
            throw WorldFileError(world_path_ + ": no floor plan: troupe's arena is the floorplan's extent; add one, e.g. "
                                               "floorplan( size [16 16 0.8] pose [0 0 0 0] bitmap \"map.png\" ) (docs/STAGE.md)");
        arena_from_floorplan();
        for (const Placed& p : placed_) convert(p);
        if (homes_.empty() && options_.home) {
            const RectDef& h = *options_.home;
            homes_.push_back("{x_min_m: " + num(h.x_min_m) + ", x_max_m: " + num(h.x_max_m) + ", y_min_m: " + num(h.y_min_m) +
                             ", y_max_m: " + num(h.y_max_m) + "}   # --home");
        }
        if (homes_.empty())
            throw WorldFileError(world_path_ + ": no home: a troupe world needs one; add a model named \"home\", e.g. "
                                               "model( name \"home\" pose [x y 0 0] size [w h 0.01] obstacle_return 0 ), "
                                               "or give troupe-import-stage --home X_MIN,X_MAX,Y_MIN,Y_MAX (docs/STAGE.md)");
        write();
        return out_;
    }

private:
    [[noreturn]] void fail(const StageWhere& at, const std::string& word, const std::string& what) const {
        throw WorldFileError(at.at() + ": " + (word.empty() ? "" : "'" + word + "': ") + what);
    }
    void warn(const StageWhere& at, const std::string& word, const std::string& what) {
        const std::string w = at.at() + ": warning: " + (word.empty() ? "" : "'" + word + "': ") + what;
        if (warned_.insert(w).second) out_.warnings.push_back(w);
    }

    // Every property of e is read, warned of, or an error: nothing passes unseen.
    void check_properties(const StageEntity& e, Role role) {
        const auto& used = used_properties(role);
        for (const StageProperty& p : e.properties) {
            if (role == Role::Block && p.name.rfind("point[", 0) == 0) continue;
            if (used.count(p.name)) continue;
            if (const auto w = role_warning(role, p.name)) { warn(p.where, p.name, *w); continue; }
            if (const auto w = no_effect(p.name)) { warn(p.where, p.name, *w); continue; }
            if (const auto w = stage3(p.name)) fail(p.where, p.name, *w);
            fail(p.where, p.name, std::string("is not a property troupe reads for a ") + role_name(role) + " (docs/STAGE.md lists them)");
        }
    }

    // --- reading values ---
    double number(const StageProperty& p, std::size_t i) const {
        if (i >= p.values.size()) fail(p.where, p.name, "has " + std::to_string(p.values.size()) + " values; needs at least " + std::to_string(i + 1));
        if (p.values[i].is_string) fail(p.where, p.name, "must be a number (got \"" + p.values[i].text + "\")");
        return p.values[i].number;
    }
    double number_or(const StageEntity& e, const char* name, double fallback) const {
        const StageProperty* p = e.find(name);
        if (!p) return fallback;
        if (p->tuple) fail(p->where, p->name, "is one number, not a tuple");
        return number(*p, 0);
    }
    std::string string_or(const StageEntity& e, const char* name, const std::string& fallback) const {
        const StageProperty* p = e.find(name);
        if (!p) return fallback;
        if (p->tuple || p->values.empty() || !p->values[0].is_string) fail(p->where, p->name, "must be a \"string\"");
        return p->values[0].text;
    }
    // A tuple of up to n numbers; missing ones keep the defaults (Stage reads them so).
    std::vector<double> tuple(const StageEntity& e, const char* name, std::vector<double> defaults) {
        const StageProperty* p = e.find(name);
        if (!p) return defaults;
        if (!p->tuple) fail(p->where, p->name, "must be a tuple [ ... ]");
        if (p->values.size() > defaults.size())
            fail(p->where, p->name, "has " + std::to_string(p->values.size()) + " values; at most " + std::to_string(defaults.size()));
        for (std::size_t i = 0; i < p->values.size(); ++i) defaults[i] = number(*p, i);
        return defaults;
    }
    Pose pose_of(const StageEntity& e, const char* name = "pose") {
        const StageProperty* p = e.find(name);
        if (p && p->tuple && p->values.size() == 3)
            warn(p->where, name, "Stage 4 reads [x y z a]: the third value is a height, not the heading (it reads [x y z] here, heading 0)");
        const std::vector<double> v = tuple(e, name, {0, 0, 0, 0});
        return {v[0], v[1], v[3]};
    }
    std::pair<double, double> size_of(const StageEntity& e, double dx, double dy) {
        const std::vector<double> v = tuple(e, "size", {dx, dy, 1.0});
        const StageProperty* p = e.find("size");
        if (p && (!(v[0] > 0) || !(v[1] > 0))) fail(p->where, "size", "must be greater than 0 (got [" + num(v[0]) + " " + num(v[1]) + "])");
        return {v[0], v[1]};
    }
    // The model's body: its pose moved by its origin (Stage's offset of the body from the pose, in the model's frame).
    Pose body_of(const Placed& p) { return compose(p.world, pose_of(*p.e, "origin")); }

    std::optional<std::uint32_t> colour_of(const StageEntity& e) {
        if (const StageProperty* rgba = e.find("color_rgba")) {
            std::vector<double> v = tuple(e, "color_rgba", {0, 0, 0, 1});
            std::uint32_t c = 0;
            for (int i = 0; i < 3; ++i) {
                if (v[i] < 0 || v[i] > 1) fail(rgba->where, "color_rgba", "each of [r g b a] lies from 0 to 1");
                c = c << 8 | static_cast<std::uint32_t>(std::lround(v[i] * 255));
            }
            return c;
        }
        const StageProperty* p = e.find("color");
        if (!p) return std::nullopt;
        const std::string name = string_or(e, "color", "");
        if (name == "random") fail(p->where, "color", "\"random\" differs on every run; troupe's worlds are the same on every run: name a colour");
        if (name.empty()) return 0xFF0000;  // Stage: an empty name is red
        const auto c = stage_colour(name);
        if (!c) fail(p->where, name, "is not a colour troupe knows (X11 names such as \"red\", \"gray30\", \"dark green\", or \"#rrggbb\")");
        return c;
    }

    // --- the tree ---
    static bool is_home_name(const std::string& n) {
        if (n.rfind("home", 0) != 0) return false;
        return n.size() == 4 || !std::isalpha(static_cast<unsigned char>(n[4]));
    }

    Role classify_model(const StageEntity& e) {
        if (e.is_a("floorplan") || e.find("bitmap")) return Role::Floorplan;
        if (e.is_a("home") || is_home_name(string_or(e, "name", ""))) return Role::Home;
        if (number_or(e, "gripper_return", 0) != 0) return Role::Puck;
        if (number_or(e, "mass", 0) > 0) return Role::Object;
        if (number_or(e, "obstacle_return", 1) != 0) return Role::Obstacle;
        return Role::Inert;
    }

    void walk(const StageEntity& e, const Pose& parent, bool inside_movable) {
        const std::string& t = e.type;
        if (t == "window") {
            warn(e.where, e.kind(), "the GUI window draws only: not converted");
            return;
        }
        if (t == "position") {
            if (inside_movable) fail(e.where, e.kind(), "a robot inside a puck or object");
            placed_.push_back({&e, compose(parent, pose_of(e)), Role::Robot});
            return;
        }
        if (t == "ranger" || t == "blobfinder" || t == "fiducial" || t == "gripper" || t == "sensor")
            fail(e.where, e.kind(), "a " + t + " belongs on a position model (a robot)");
        if (t == "block") fail(e.where, "block", "a block belongs inside a model");
        if (t != "model" && t != "floorplan" && t != "home") unsupported(e);  // the last two: as if map.inc defined them
        const Role role = classify_model(e);
        if (inside_movable) fail(e.where, e.kind(), "troupe's pucks and objects are single shapes: a model inside one cannot be converted");
        const Pose world = compose(parent, pose_of(e));
        placed_.push_back({&e, world, role});
        if (role == Role::Floorplan) {
            if (floorplan_) fail(e.where, e.kind(), "a second floor plan (the first is at " + floorplan_->e->where.at() + "); troupe's world has one");
            floorplan_ = placed_.back();
        }
        for (const StageEntity& c : e.children) {
            if (c.type == "block") continue;  // the model's own outline
            walk(c, world, role == Role::Puck || role == Role::Object);
        }
    }

    [[noreturn]] void unsupported(const StageEntity& e) const {
        static const std::map<std::string, std::string> why = {
            {"camera", "troupe has no camera image (its blobfinder reports blobs: write a blobfinder)"},
            {"laser", "is Stage 3's; Stage 4 (and troupe) read a ranger with a sensor of many samples (Stage's sicklaser)"},
            {"actuator", "troupe has no actuator model"},
            {"lightindicator", "troupe has no light indicator"},
            {"blinkenlight", "troupe has no blinking light"},
            {"bumper", "Stage 4 has no bumper; troupe's bumper is a robot model's device (docs/DEVICES.md)"},
            {"wifi", "troupe has no radio model"},
        };
        const auto it = why.find(e.type);
        fail(e.where, e.kind(), it != why.end() ? it->second
                                          : (e.type == e.kind() ? std::string() : "a " + e.type + ": ") +
                                                "not a Stage model type troupe converts (docs/STAGE.md lists them)");
    }

    // --- the arena ---
    void arena_from_floorplan() {
        const Placed& fp = *floorplan_;
        const Pose body = body_of(fp);
        if (std::abs(std::remainder(body.a_deg, 360.0)) > 1e-9) fail(fp.e->where, fp.e->kind(), "a rotated floor plan: troupe's arena is axis-aligned (give pose [x y z 0])");
        std::tie(width_m_, height_m_) = size_of(*fp.e, 0.4, 0.4);
        shift_x_ = body.x - width_m_ / 2;
        shift_y_ = body.y - height_m_ / 2;
    }
    double tx(double x) const { return x - shift_x_; }
    double ty(double y) const { return y - shift_y_; }
    void require_inside(const StageEntity& e, double x, double y) const {
        const double slack = 1e-9;
        if (tx(x) < -slack || ty(y) < -slack || tx(x) > width_m_ + slack || ty(y) > height_m_ + slack)
            fail(e.where, e.kind(), "(" + num(x) + ", " + num(y) + ") lies outside the floor plan (" + num(shift_x_) + " to " +
                                        num(shift_x_ + width_m_) + ", " + num(shift_y_) + " to " + num(shift_y_ + height_m_) + ")");
    }

    void convert(const Placed& p) {
        check_properties(*p.e, p.role);
        if (p.role == Role::Home || p.role == Role::Puck || p.role == Role::Inert)
            for (const StageEntity& c : p.e->children)
                if (c.type == "block")
                    warn(c.where, "block", std::string("a ") + role_name(p.role) + "'s outline is its size in troupe: the block is not converted");
        switch (p.role) {
        case Role::Floorplan: floor_plan(p); break;
        case Role::Home: home(p); break;
        case Role::Obstacle:
            obstacle(p);
            if (number_or(*p.e, "fiducial_return", 0) != 0)
                warn(p.e->where, string_or(*p.e, "name", p.e->kind()),
                     "an obstacle with a fiducial_return: troupe's beacon for it lies at its centre, where the obstacle's own edges hide "
                     "it from fiducial finders with occlusion (give the beacon a model of its own with obstacle_return 0 beside it)");
            beacon(p);
            break;
        case Role::Inert:
            warn(p.e->where, string_or(*p.e, "name", p.e->kind()),
                 number_or(*p.e, "fiducial_return", 0) != 0 ? "blocks nothing (obstacle_return 0): a beacon fiducial finders see stands for it"
                                                            : "blocks nothing (obstacle_return 0) and is no home: nothing in troupe stands for it");
            beacon(p);
            break;
        case Role::Puck: puck(p); break;
        case Role::Object: object(p); break;
        case Role::Robot: robot(p); break;
        default: break;
        }
    }

    void floor_plan(const Placed& p) {
        const StageEntity& e = *p.e;
        if (number_or(e, "boundary", 1) == 0) warn(e.find("boundary")->where, "boundary", "troupe's arena always has its four walls");
        if (number_or(e, "obstacle_return", 1) == 0)
            warn(e.find("obstacle_return")->where, "obstacle_return", "troupe's floor plan walls always block robots");
        if (number_or(e, "fiducial_return", 0) != 0) warn(e.find("fiducial_return")->where, "fiducial_return", "the floor plan is no beacon in troupe");
        for (const StageEntity& c : e.children)
            if (c.type == "block") fail(c.where, "block", "a floor plan's walls come from its bitmap (or its size alone): blocks in it are not converted");
        const StageProperty* b = e.find("bitmap");
        if (!b) return;  // the arena alone
        const std::string file = string_or(e, "bitmap", "");
        if (file.empty()) fail(b->where, "bitmap", "is empty");
        fs::path image = fs::path(file).is_absolute() ? fs::path(file) : fs::path(base_dir_) / file;
        image = fs::absolute(image).lexically_normal();
        std::error_code ec;
        if (!fs::is_regular_file(image, ec)) fail(b->where, file, "no such image (looked for " + image.string() + ")");
        std::string shown = image.string();
        if (!options_.image_base_dir.empty()) shown = image.lexically_relative(fs::absolute(options_.image_base_dir).lexically_normal()).string();
        floor_plan_ = "floor_plan:\n  image: " + yaml_quoted(shown) + "\n  size_m: [" + num(width_m_) + ", " + num(height_m_) + "]\n";
    }

    void home(const Placed& p) {
        const Pose body = body_of(p);
        auto [sx, sy] = size_of(*p.e, 0.4, 0.4);
        const double turns = body.a_deg / 90.0;
        if (std::abs(turns - std::round(turns)) > 1e-9) fail(p.e->where, p.e->kind(), "a home is an axis-aligned rectangle: turn it by a multiple of 90 degrees");
        if (static_cast<long long>(std::llround(turns)) % 2 != 0) std::swap(sx, sy);
        require_inside(*p.e, body.x - sx / 2, body.y - sy / 2);
        require_inside(*p.e, body.x + sx / 2, body.y + sy / 2);
        homes_.push_back("{x_min_m: " + num(tx(body.x - sx / 2)) + ", x_max_m: " + num(tx(body.x + sx / 2)) + ", y_min_m: " +
                         num(ty(body.y - sy / 2)) + ", y_max_m: " + num(ty(body.y + sy / 2)) + "}");
        if (number_or(*p.e, "obstacle_return", 1) != 0 && p.e->find("obstacle_return"))
            warn(p.e->find("obstacle_return")->where, "obstacle_return", "a home region blocks nothing in troupe");
    }

    // The model's outline in the world frame: its blocks scaled to its size (as Stage scales them), or its size as a box.
    std::vector<std::vector<std::pair<double, double>>> outline(const Placed& p) {
        const StageEntity& e = *p.e;
        const auto [sx, sy] = size_of(e, 0.4, 0.4);
        const Pose body = body_of(p);
        std::vector<std::vector<std::pair<double, double>>> polygons;
        for (const StageEntity& c : e.children) {
            if (c.type != "block") continue;
            check_properties(c, Role::Block);
            no_children(c);
            const double n = number_or(c, "points", 0);
            if (n < 3 || n > 256 || n != std::floor(n)) fail(c.where, "points", "a block has 3 to 256 points (a troupe polygon's most) (got " + num(n) + ")");
            std::vector<std::pair<double, double>> poly;
            for (int i = 0; i < static_cast<int>(n); ++i) {
                const std::string key = "point[" + std::to_string(i) + "]";
                const StageProperty* pt = c.find(key);
                if (!pt) fail(c.where, key, "missing: the block has points " + num(n));
                if (!pt->tuple || pt->values.size() != 2) fail(pt->where, key, "must be [x y]");
                poly.emplace_back(number(*pt, 0), number(*pt, 1));
            }
            polygons.push_back(std::move(poly));
        }
        if (polygons.empty()) polygons.push_back({{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}});
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (const auto& poly : polygons)
            for (const auto& [x, y] : poly) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        const double bw = std::max(x1 - x0, 1e-12), bh = std::max(y1 - y0, 1e-12);
        for (auto& poly : polygons)
            for (auto& [x, y] : poly) {
                const Pose q = compose(body, {(x - (x0 + x1) / 2) * sx / bw, (y - (y0 + y1) / 2) * sy / bh, 0});
                x = q.x, y = q.y;
            }
        return polygons;
    }

    void obstacle(const Placed& p) {
        for (const auto& poly : outline(p)) {
            double area2 = 0;
            for (std::size_t i = 0; i < poly.size(); ++i) {
                const auto& [ax, ay] = poly[i];
                const auto& [bx, by] = poly[(i + 1) % poly.size()];
                area2 += ax * by - bx * ay;
                require_inside(*p.e, ax, ay);
            }
            if (std::abs(area2) < 1e-12) fail(p.e->where, p.e->kind(), "its outline has no area");
            std::string s = "  - {polygon: [";
            for (std::size_t i = 0; i < poly.size(); ++i) s += (i ? ", [" : "[") + num(tx(poly[i].first)) + ", " + num(ty(poly[i].second)) + "]";
            obstacles_.push_back(s + "]}   # " + p.e->where.at());
        }
    }

    void beacon(const Placed& p) {
        const double id = number_or(*p.e, "fiducial_return", 0);
        if (id == 0) return;
        const StageProperty* at = p.e->find("fiducial_return");
        if (id < 1 || id > 2147483647 || id != std::floor(id)) fail(at->where, "fiducial_return", "a beacon's id is a whole number from 1 (got " + num(id) + ")");
        const auto n = static_cast<long long>(id);
        if (const auto [it, fresh] = beacon_ids_.emplace(n, at->where.at()); !fresh)
            fail(at->where, "fiducial_return", std::to_string(n) + " is also the beacon at " + it->second + "'s; troupe's beacons have ids of their own");
        const Pose body = body_of(p);
        require_inside(*p.e, body.x, body.y);
        beacons_.push_back("  - {id: " + std::to_string(n) + ", x_m: " + num(tx(body.x)) + ", y_m: " + num(ty(body.y)) + "}   # " + p.e->where.at());
    }

    void puck(const Placed& p) {
        const StageEntity& e = *p.e;
        const auto c = colour_of(e);
        const char* colour = !c ? nullptr : *c == 0xFF0000 ? "red" : *c == 0x00FF00 ? "green" : *c == 0x0000FF ? "blue" : nullptr;
        const auto [sx, sy] = size_of(e, 0.4, 0.4);
        if (!colour || std::max(sx, sy) > 0.3)
            fail(e.find("gripper_return")->where, "gripper_return",
                 "troupe's gripper holds only pucks: red, green or blue (\"red\", \"green\", \"blue\"), at most 0.3 m across (docs/STAGE.md)");
        const double radius = std::max(sx, sy) / 2, mass = number_or(e, "mass", 0);
        if (!pucks_.empty() && (radius != puck_radius_m_ || mass != puck_mass_kg_))
            fail(e.where, e.kind(), "troupe's pucks are all alike: this one's size or mass differs from the puck at " + first_puck_);
        if (pucks_.empty()) puck_radius_m_ = radius, puck_mass_kg_ = mass, first_puck_ = e.where.at();
        if (number_or(e, "obstacle_return", 1) == 0) warn(e.find("obstacle_return")->where, "obstacle_return", "troupe's pucks are bodies robots push");
        const Pose body = body_of(p);
        pucks_.push_back("    - {x_m: " + num(tx(body.x)) + ", y_m: " + num(ty(body.y)) + ", colour: " + colour + "}   # " + e.where.at());
    }

    void object(const Placed& p) {
        const StageEntity& e = *p.e;
        const auto [sx, sy] = size_of(e, 0.4, 0.4);
        for (const StageEntity& c : e.children)
            if (c.type == "block") warn(c.where, "block", "troupe's movable objects are boxes of the model's size");
        if (number_or(e, "obstacle_return", 1) == 0) warn(e.find("obstacle_return")->where, "obstacle_return", "troupe's objects are bodies robots push");
        std::string kind = "  - {name: NAME, shape: box, size_m: [" + num(sx) + ", " + num(sy) + "], mass_kg: " + num(number_or(e, "mass", 0));
        if (e.find("friction")) {
            const double f = number_or(e, "friction", 0);
            if (f < 0 || f > 1) fail(e.find("friction")->where, "friction", "troupe's friction lies from 0 to 1 (got " + num(f) + ")");
            kind += ", friction: " + num(f);
        }
        if (number_or(e, "blob_return", 1) != 0) kind += ", colour: " + hex_colour(colour_of(e).value_or(0xFF0000));
        kind += "}";
        const std::string name = unique_variant(kinds_, plain(e.kind() == "model" ? "object" : e.kind()), kind, e);
        const Pose body = body_of(p);
        require_inside(e, body.x, body.y);
        objects_.push_back("  - {kind: " + name + ", x_m: " + num(tx(body.x)) + ", y_m: " + num(ty(body.y)) + ", heading_deg: " + num(body.a_deg) +
                           "}   # " + e.where.at());
    }

    // A name for the text: the first variant of a base takes the base, a different one base_2, base_3, ...
    // At most kMaxVariants in all (troupe's loader takes 1,024 robot models and object
    // kinds), so the linear search stays short however many models a world has.
    std::string unique_variant(std::vector<std::pair<std::string, std::string>>& variants, const std::string& base, const std::string& text,
                               const StageEntity& e) const {
        int count = 0;
        for (const auto& [n, t] : variants) {
            if (n == base || n.rfind(base + "_", 0) == 0) ++count;
            if ((n == base || n.rfind(base + "_", 0) == 0) && t == text) return n;
        }
        if (variants.size() >= kMaxVariants)
            fail(e.where, e.kind(), "more than " + std::to_string(kMaxVariants) +
                                        " different robot models or object kinds (troupe takes at most 1024 of each)");
        const std::string name = count == 0 ? base : base + "_" + std::to_string(count + 1);
        variants.emplace_back(name, text);
        return name;
    }
    static constexpr std::size_t kMaxVariants = 1025;
    static std::string plain(const std::string& s) {
        std::string out;
        for (const char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') ? c : '_';
        if (out.size() > 48) out.resize(48);
        return out == "default" ? "stage_default" : out;
    }

    // --- robots ---
    std::string pose3(const Pose& p) { return "[" + num(p.x) + ", " + num(p.y) + ", " + num(p.a_deg) + "]"; }

    void ranger(const StageEntity& r, std::vector<std::string>& devices, bool& has_laser) {
        check_properties(r, Role::Ranger);
        const Pose rp = pose_of(r);
        struct Group { double min, max, fov, sd; std::vector<std::string> beams; };
        std::vector<Group> groups;
        int sensors = 0;
        for (const StageEntity& s : r.children) {
            if (s.type == "block") { warn(s.where, "block", "draws only (a device has no body in troupe)"); no_children(s); continue; }
            if (s.type != "sensor") fail(s.where, s.kind(), "a ranger holds sensor( ... ) models only");
            ++sensors;
            check_properties(s, Role::Sensor);
            no_children(s);
            const Pose sp = pose_of(s);
            const std::vector<double> range = tuple(s, "range", {0.0, 5.0});
            const double fov = s.find("fov") ? number_or(s, "fov", 0) : 0.1 * 180.0 / kPi;  // Stage's default: 0.1 rad
            const double samples = number_or(s, "samples", 1);
            const std::vector<double> noise = tuple(s, "noise", {0, 0, 0});
            if (noise[0] < 0) fail(s.find("noise")->where, "noise", "a variance is never below 0");
            if (noise[1] != 0 || noise[2] != 0)
                warn(s.find("noise")->where, "noise", "troupe's range noise is Gaussian of a fixed deviation: the proportional and angular parts are dropped");
            const double sd = std::sqrt(noise[0]);
            const StageWhere at = s.find("range") ? s.find("range")->where : s.where;
            if (!(range[0] >= 0 && range[1] > range[0])) fail(at, "range", "must be [min max] with 0 <= min < max");
            if (samples < 1 || samples > 4096 || samples != std::floor(samples))
                fail(s.find("samples")->where, "samples", "a sensor has 1 to 4096 samples (got " + num(samples) + ")");
            const int n = static_cast<int>(samples);
            if (n > 1) {
                // A laser-like sensor: Stage's rays spread edge to edge over the field of view, as troupe's laser's.
                if (!has_laser && range[0] == 0 && fov >= 1 && fov <= 359 && range[1] >= 0.1 && range[1] <= 100) {
                    has_laser = true;
                    std::string d = "{type: laser, pose: " + pose3(compose(rp, sp)) + ", samples: " + std::to_string(n) + ", fov_deg: " + num(fov) +
                                    ", max_range_m: " + num(range[1]);
                    if (sd > 0) d += ", noise_sd_m: " + num(sd);
                    devices.push_back(d + "}   # " + s.where.at());
                    continue;
                }
                if (n > 1024) fail(s.find("samples")->where, "samples", "a second laser-like sensor becomes a ranger of one beam per sample: at most 1024");
                std::string beams;
                for (int k = 0; k < n; ++k) {
                    const double yaw = sp.a_deg - fov / 2 + k * fov / (n - 1);
                    beams += (k ? ", [" : "[") + num(sp.x) + ", " + num(sp.y) + ", " + num(yaw) + "]";
                }
                std::string d = "{type: ranger, pose: " + pose3(rp) + ", beams: [" + beams + "], fov_deg: 0, rays_per_beam: 1, min_range_m: " +
                                num(range[0]) + ", max_range_m: " + num(range[1]);
                if (sd > 0) d += ", noise_sd_m: " + num(sd);
                devices.push_back(d + "}   # " + s.where.at());
                continue;
            }
            if (fov > 180 || fov < 0) fail(s.find("fov")->where, "fov", "a troupe ranger's beam is 0 to 180 degrees wide (got " + num(fov) + ")");
            const std::string beam = "[" + num(sp.x) + ", " + num(sp.y) + ", " + num(sp.a_deg) + "]";
            if (groups.empty() || groups.back().min != range[0] || groups.back().max != range[1] || groups.back().fov != fov || groups.back().sd != sd)
                groups.push_back({range[0], range[1], fov, sd, {}});
            groups.back().beams.push_back(beam);
        }
        if (sensors == 0) warn(r.where, r.kind(), "a ranger without sensor( ... ) reads nothing: not converted");
        for (const Group& g : groups) {
            std::string beams;
            for (std::size_t k = 0; k < g.beams.size(); ++k) beams += (k ? ", " : "") + g.beams[k];
            std::string d = "{type: ranger, pose: " + pose3(rp) + ", beams: [" + beams + "], fov_deg: " + num(g.fov) + ", min_range_m: " +
                            num(g.min) + ", max_range_m: " + num(g.max);
            if (g.sd > 0) d += ", noise_sd_m: " + num(g.sd);
            devices.push_back(d + "}   # " + r.where.at());
        }
    }

    void robot(const Placed& p) {
        const StageEntity& e = *p.e;
        const std::string drive = string_or(e, "drive", "diff");
        if (drive != "diff") fail(e.find("drive")->where, drive, "troupe's robots have a differential drive (\"diff\") only");
        const std::string loc = string_or(e, "localization", "gps");
        if (loc != "gps" && loc != "odom") fail(e.find("localization")->where, loc, "Stage's localization is \"gps\" or \"odom\"");
        if (loc == "odom") {
            const std::vector<double> err = tuple(e, "odom_error", {0, 0, 0, 0});
            if (std::any_of(err.begin(), err.end(), [](double v) { return v != 0; }))
                warn(e.find("odom_error")->where, "odom_error", "troupe's odometry is exact (position2d; GPS gives the true pose)");
        } else if (e.find("odom_error")) {
            warn(e.find("odom_error")->where, "odom_error", "read only with localization \"odom\"; troupe's odometry is exact");
        }
        if (const StageProperty* o = e.find("localization_origin"))
            warn(o->where, "localization_origin", "troupe's odometry starts at the robot's start pose (Stage's default)");
        if (e.find("origin")) warn(e.find("origin")->where, "origin", "troupe's robot is a disc centred on its pose: the offset is dropped");
        if (e.find("color")) warn(e.find("color")->where, "color", "troupe's blobfinders see pucks and objects, not robots: the colour draws only");
        if (e.find("blob_return")) warn(e.find("blob_return")->where, "blob_return", "troupe's blobfinders never see robots");
        if (e.find("ranger_return") && number_or(e, "ranger_return", 1) < 0)
            warn(e.find("ranger_return")->where, "ranger_return", "troupe's lasers and rangers see every robot");
        if (e.find("gripper_return") && number_or(e, "gripper_return", 0) != 0)
            warn(e.find("gripper_return")->where, "gripper_return", "troupe's grippers hold pucks only");
        if (e.find("obstacle_return") && number_or(e, "obstacle_return", 1) == 0)
            warn(e.find("obstacle_return")->where, "obstacle_return", "troupe's robots always collide");

        const auto [sx, sy] = size_of(e, 0.4, 0.4);
        const double radius = std::max(sx, sy) / 2;
        const std::vector<double> vb = tuple(e, "velocity_bounds", {-1, 1, -1, 1, -1, 1, -90, 90});
        if (e.find("velocity_bounds") && (vb[2] != 0 || vb[3] != 0) && drive == "diff" && e.find("velocity_bounds")->values.size() > 2)
            warn(e.find("velocity_bounds")->where, "velocity_bounds", "a differential drive does not move sideways: the y bounds are dropped");
        std::string model = "radius_m: " + num(radius) + "\n    max_speed_mps: " + num(std::max(std::abs(vb[0]), std::abs(vb[1]))) +
                            "\n    max_turn_rate_dps: " + num(std::max(std::abs(vb[6]), std::abs(vb[7])));
        if (number_or(e, "mass", 0) > 0) model += "\n    mass_kg: " + num(number_or(e, "mass", 0));
        std::vector<std::string> devices;
        bool has_laser = false, has_blobfinder = false, has_gripper = false;
        for (const StageEntity& c : e.children) {
            if (c.type == "block") {
                warn(c.where, "block", "troupe's robot is a disc of radius " + num(radius) + " m (half the larger side of its size)");
                continue;
            }
            if (c.type == "ranger") { ranger(c, devices, has_laser); continue; }
            if (c.type == "blobfinder") {
                check_properties(c, Role::Blobfinder);
                if (has_blobfinder) fail(c.where, c.kind(), "a troupe robot model has at most one blobfinder");
                has_blobfinder = true;
                if (const StageProperty* col = c.find("colors"))
                    warn(col->where, "colors", "troupe's blobfinder reports every puck and coloured object, not a list of colours");
                if (c.find("colors_count") && !c.find("colors")) warn(c.find("colors_count")->where, "colors_count", "no colors follow");
                Pose bp = pose_of(c);
                bp.a_deg += c.find("pan") ? number_or(c, "pan", 0) : 0;
                const std::vector<double> image = tuple(c, "image", {80, 60});
                devices.push_back("{type: blobfinder, pose: " + pose3(bp) + ", fov_deg: " + num(c.find("fov") ? number_or(c, "fov", 0) : 60) +
                                  ", max_range_m: " + num(number_or(c, "range", 12)) + ", image_width_px: " + num(image[0]) +
                                  ", image_height_px: " + num(image[1]) + "}   # " + c.where.at());
                no_children(c);
                continue;
            }
            if (c.type == "fiducial") {
                check_properties(c, Role::Fiducial);
                if (c.find("range_max_id"))
                    warn(c.find("range_max_id")->where, "range_max_id", "troupe's finder reads the id of everything it sees, out to range_max");
                devices.push_back("{type: fiducial, pose: " + pose3(pose_of(c)) + ", min_range_m: " + num(number_or(c, "range_min", 0)) +
                                  ", max_range_m: " + num(number_or(c, "range_max", 8)) + ", fov_deg: " + num(c.find("fov") ? number_or(c, "fov", 0) : 180) +
                                  "}   # " + c.where.at());
                no_children(c);
                continue;
            }
            if (c.type == "gripper") {
                check_properties(c, Role::Gripper);
                if (has_gripper) fail(c.where, c.kind(), "a troupe robot model has at most one gripper");
                has_gripper = true;
                if (c.find("pose")) warn(c.find("pose")->where, "pose", "troupe's gripper sits at the front of the body");
                devices.push_back("{type: gripper}   # " + c.where.at());
                no_children(c);
                continue;
            }
            if (c.type == "model") {
                check_properties(c, Role::Part);
                warn(c.where, c.kind(), "a part of the robot's body: troupe's robot is a disc of radius " + num(radius) + " m");
                no_children(c);
                continue;
            }
            if (c.type == "position") fail(c.where, c.kind(), "a robot on a robot: troupe's robots are single bodies");
            if (c.type == "sensor") fail(c.where, "sensor", "a sensor belongs inside a ranger( ... )");
            unsupported(c);
        }
        std::string text = model + "\n    devices:";
        if (devices.empty()) text += " []";
        for (const std::string& d : devices) text += "\n      - " + d;
        const std::string model_name = unique_variant(models_, plain(e.kind()), text, e);

        std::string name = string_or(e, "name", "");
        if (name.empty()) name = "robot" + std::to_string(robots_.size());
        if (!is_plain_name(name) || name.size() > 50)
            fail(e.find("name")->where, name, "troupe's robot names are 1 to 50 letters, digits, '_' or '-'");
        if (const auto [it, fresh] = robot_names_.emplace(name, e.where.at()); !fresh)
            fail(e.where, name, "is also the name of the robot at " + it->second);
        const double fid = number_or(e, "fiducial_return", 0);
        robots_.push_back({name, model_name, tx(p.world.x), ty(p.world.y), p.world.a_deg, fid, e.where});
    }

    void no_children(const StageEntity& c) {
        for (const StageEntity& g : c.children) fail(g.where, g.kind(), std::string("a ") + c.type + " holds no models in troupe");
    }

    // --- the text ---
    void write() {
        std::ostringstream y;
        y << "# " << world_path_ << " converted from Stage's world file by troupe-import-stage (docs/STAGE.md).\n"
          << "# Each item names the line of the Stage file it comes from.\n";
        std::string name = string_or(doc_.world, "name", fs::path(world_path_).stem().string());
        if (name.size() > 256) name.resize(256);
        y << "name: " << yaml_quoted(name) << "\n";
        const double interval_ms = number_or(doc_.world, "interval_sim", 100);
        y << "time_step_s: " << num(interval_ms / 1000.0) << "   # interval_sim " << num(interval_ms) << " ms\n";
        const double quit = number_or(doc_.world, "quit_time", 0);
        if (quit > 0) y << "time_limit_s: " << num(quit) << "   # quit_time\n";
        else y << "# no quit_time: troupe's time limit is its default (docs/WORLDS.md)\n";
        y << "arena: {width_m: " << num(width_m_) << ", height_m: " << num(height_m_) << "}   # the floor plan at "
          << floorplan_->e->where.at() << "; Stage's (x, y) is troupe's (x + " << num(-shift_x_) << ", y + " << num(-shift_y_) << ")\n";
        y << "home: " << homes_.front() << "\n";
        if (homes_.size() > 1) {
            y << "homes:\n";
            for (std::size_t i = 1; i < homes_.size(); ++i) y << "  - " << homes_[i] << "\n";
        }
        y << floor_plan_;
        if (!obstacles_.empty()) {
            y << "obstacles:\n";
            for (const std::string& o : obstacles_) y << o << "\n";
        }
        if (!kinds_.empty()) {
            y << "object_kinds:\n";
            for (const auto& [n, t] : kinds_) {
                std::string line = t;
                line.replace(line.find("NAME"), 4, n);
                y << line << "\n";
            }
            y << "objects:\n";
            for (const std::string& o : objects_) y << o << "\n";
        }
        if (!pucks_.empty()) {
            y << "pucks:\n  radius_m: " << num(puck_radius_m_) << "\n";
            if (puck_mass_kg_ > 0) y << "  mass_kg: " << num(puck_mass_kg_) << "\n";
            y << "  list:\n";
            for (const std::string& pk : pucks_) y << pk << "\n";
        }
        if (!models_.empty()) {
            y << "robot_models:\n";
            for (const auto& [n, t] : models_) y << "  - name: " << n << "\n    " << t << "\n";
        }
        // A robot's fiducial_return is its fiducial id only when no other robot has the same.
        std::map<double, int> ids;
        for (const RobotOut& r : robots_)
            if (r.fiducial != 0) ++ids[r.fiducial];
        if (!robots_.empty()) {
            y << "robots:\n";
            for (const RobotOut& r : robots_) {
                y << "  - {name: " << r.name << ", model: " << r.model << ", x_m: " << num(r.x) << ", y_m: " << num(r.y)
                  << ", heading_deg: " << num(r.a);
                if (r.fiducial != 0 && ids[r.fiducial] == 1 && r.fiducial >= 1 && r.fiducial == std::floor(r.fiducial) && r.fiducial <= 2147483647)
                    y << ", fiducial_id: " << static_cast<long long>(r.fiducial);
                else if (r.fiducial != 0)
                    warn(r.where, r.name, "fiducial_return " + num(r.fiducial) + " is not one robot's own: troupe gives it its index + 1");
                y << "}   # " << r.where.at() << "\n";
            }
        }
        if (!beacons_.empty()) {
            y << "beacons:\n";
            for (const std::string& b : beacons_) y << b << "\n";
        }
        out_.yaml = y.str();
    }

    struct RobotOut {
        std::string name, model;
        double x, y, a, fiducial;
        StageWhere where;
    };

    const StageDocument& doc_;
    std::string world_path_, base_dir_;
    const StageConvertOptions& options_;
    StageConversion out_;
    std::set<std::string> warned_;
    std::vector<Placed> placed_;
    std::optional<Placed> floorplan_;
    double width_m_ = 0, height_m_ = 0, shift_x_ = 0, shift_y_ = 0;
    std::vector<std::string> homes_, obstacles_, objects_, pucks_, beacons_;
    std::string floor_plan_;
    std::vector<std::pair<std::string, std::string>> kinds_, models_;
    double puck_radius_m_ = 0, puck_mass_kg_ = 0;
    std::string first_puck_;
    std::vector<RobotOut> robots_;
    std::map<std::string, std::string> robot_names_;
    std::map<long long, std::string> beacon_ids_;
};

StageConversion convert(const std::function<StageDocument()>& parse, const std::string& name, const std::string& base_dir,
                        const StageConvertOptions& options) {
    StageDocument doc;
    try {
        doc = parse();
    } catch (const StageSyntaxError& e) {
        throw WorldFileError(e.what());
    }
    return Converter(doc, name, base_dir, options).run();
}

void print_warnings_once(const std::string& path, const std::vector<std::string>& warnings) {
    static std::mutex m;
    static std::set<std::string> done;
    std::lock_guard<std::mutex> lock(m);
    if (!done.insert(path).second) return;
    for (const std::string& w : warnings) std::fprintf(stderr, "%s\n", w.c_str());
}

}  // namespace

bool is_stage_world_path(const std::string& path) {
    return path.size() > 6 && path.compare(path.size() - 6, 6, ".world") == 0;
}

StageConversion convert_stage_world_file(const std::string& path, const StageConvertOptions& options) {
    return convert([&] { return parse_stage_file(path, options.limits); }, path, fs::path(path).parent_path().string(), options);
}

StageConversion convert_stage_world_text(const std::string& text, const std::string& name, const std::string& base_dir,
                                         const StageConvertOptions& options) {
    return convert([&] { return parse_stage_text(text, name, base_dir, options.limits); }, name, base_dir, options);
}

std::string stage_world_yaml(const std::string& path) {
    const StageConversion c = convert_stage_world_file(path);
    print_warnings_once(path, c.warnings);
    return c.yaml;
}

WorldDef load_stage_world_file(const std::string& path) {
    return load_world_text(stage_world_yaml(path), path + " (as converted to YAML; troupe-import-stage shows it)");
}

}  // namespace troupe
