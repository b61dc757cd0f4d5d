#include "obstacle_sections.hpp"

#include "plain_name.hpp"
#include "polygon.hpp"
#include "world_loader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <unordered_map>

namespace troupe {

namespace {

using Reader = StrictYamlReader<WorldFileError>;

#define TROUPE_KIND_KEY(path, unit, lo, hi, field, meaning)                                                 \
    NumberKey<ObjectKindDef> {                                                                               \
        path, unit, lo, hi, false, [](const ObjectKindDef& k) { return k.field; },                           \
            [](ObjectKindDef& k, double v) { k.field = v; }, meaning                                         \
    }
const NumberKey<ObjectKindDef> kKindKeys[] = {
    TROUPE_KIND_KEY("object_kinds.radius_m", "m", 0.01, 100.0, radius_m, "a disc kind's radius (a box gives size_m: [length, width])"),
    TROUPE_KIND_KEY("object_kinds.mass_kg", "kg", 0.001, 10000.0, mass_kg, "an object's mass"),
    TROUPE_KIND_KEY("object_kinds.friction", "", 0.0, 1.0, friction, "Box2D friction coefficient against robots, pucks, walls and each other"),
    TROUPE_KIND_KEY("object_kinds.floor_damping_per_s", "1/s", 0.0, 100.0, floor_damping_per_s,
                    "linear and angular damping standing for floor friction: a pushed object slides, then stops"),
};
#undef TROUPE_KIND_KEY

std::string at_text(double x, double y) { return "(" + Reader::num(x) + ", " + Reader::num(y) + ")"; }

bool inside_arena(const ArenaDef& a, double x, double y, double margin) {
    return x - margin >= 0.0 && x + margin <= a.width_m && y - margin >= 0.0 && y + margin <= a.height_m;
}

std::string arena_text(const ArenaDef& a) { return "the " + Reader::num(a.width_m) + " x " + Reader::num(a.height_m) + " m arena"; }

ObstacleDef read_polygon(const Reader& r, const YAML::Node& n, const std::string& p, const ArenaDef& arena, std::size_t& vertices) {
    const YAML::Node list = n["polygon"];
    if (!list.IsSequence()) r.fail(list, p + ".polygon", "must be a list of [x_m, y_m] vertices");
    if (list.size() < 3) r.fail(list, p + ".polygon", "has " + std::to_string(list.size()) + " vertices; a polygon needs at least 3");
    if (list.size() > kMaxPolygonVertices)
        r.fail(list, p + ".polygon", "has " + std::to_string(list.size()) + " vertices; a polygon has at most " + std::to_string(kMaxPolygonVertices));
    vertices += list.size();
    if (vertices > kMaxObstacleVertices)
        r.fail(list, p + ".polygon", "a world's polygons have at most " + std::to_string(kMaxObstacleVertices) + " vertices together (" +
                                         std::to_string(vertices) + " by here)");
    ObstacleDef o;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string vp = p + ".polygon[" + std::to_string(i) + "]";
        const auto [x, y] = r.point(list[i], vp);
        if (!inside_arena(arena, x, y, 0.0)) r.fail(list[i], vp, at_text(x, y) + " lies outside " + arena_text(arena));
        o.vertices.push_back({x, y});
    }
    for (std::size_t i = 0; i < o.vertices.size(); ++i) {
        const std::size_t j = (i + 1) % o.vertices.size();
        if ((o.vertices[j] - o.vertices[i]).norm() < kMinObstacleEdgeM)
            r.fail(list[j], p + ".polygon[" + std::to_string(j) + "]",
                   "lies " + Reader::num((o.vertices[j] - o.vertices[i]).norm()) + " m from the vertex before it; edges are at least " +
                       Reader::num(kMinObstacleEdgeM) + " m long");
    }
    if (std::abs(signed_area_m2(o.vertices)) < 1e-6) r.fail(list, p + ".polygon", "has zero area (its vertices lie on one line)");
    if (!is_simple_polygon(o.vertices)) r.fail(list, p + ".polygon", "crosses itself (edges may meet only at their shared vertex)");
    return o;
}

void read_obstacles(const Reader& r, const YAML::Node& list, WorldDef& w) {
    if (!list.IsDefined()) return;
    if (!list.IsSequence()) r.fail(list, "obstacles", "must be a list of {polygon: [[x, y], ...]} or {circle: [x, y], radius_m: R}");
    if (list.size() > kMaxObstacles) r.fail(list, "obstacles", "a world has at most " + std::to_string(kMaxObstacles) + " obstacles");
    std::size_t vertices = 0;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string p = "obstacles[" + std::to_string(i) + "]";
        const YAML::Node n = list[i];
        r.only_keys(n, p, {"polygon", "circle", "radius_m"});
        const bool polygon = n["polygon"].IsDefined(), circle = n["circle"].IsDefined();
        if (polygon == circle) r.fail(n, p, "give either polygon or circle (with radius_m)");
        if (polygon) {
            if (n["radius_m"].IsDefined()) r.fail(n["radius_m"], p + ".radius_m", "goes with circle, not polygon");
            w.obstacles.push_back(read_polygon(r, n, p, w.arena, vertices));
            continue;
        }
        ObstacleDef o;
        o.shape = ObstacleDef::Shape::Circle;
        const auto [x, y] = r.point(n["circle"], p + ".circle");
        o.centre = {x, y};
        if (!n["radius_m"].IsDefined()) r.fail(n, p + ".radius_m", "missing (a circle needs its radius)");
        o.radius_m = r.as<double>(n["radius_m"], p + ".radius_m");
        if (!(o.radius_m > 0.0) || o.radius_m > 1000.0) r.fail(n["radius_m"], p + ".radius_m", "must be > 0 and at most 1000 m (got " + Reader::num(o.radius_m) + ")");
        if (!inside_arena(w.arena, x, y, o.radius_m))
            r.fail(n, p, at_text(x, y) + " with radius " + Reader::num(o.radius_m) + " m lies outside " + arena_text(w.arena));
        w.obstacles.push_back(o);
    }
}

// 0xRRGGBB (or a plain whole number from 0 to 16777215).
std::int32_t read_colour(const Reader& r, const YAML::Node& v, const std::string& path) {
    r.not_null(v, path);
    if (!v.IsScalar()) r.fail(v, path, "must be a colour 0xRRGGBB");
    const std::string text = v.Scalar();
    const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
    const std::string digits = hex ? text.substr(2) : text;
    bool ok = !digits.empty() && digits.size() <= (hex ? 6u : 8u);
    for (const char c : digits) ok = ok && (hex ? std::isxdigit(static_cast<unsigned char>(c)) : std::isdigit(static_cast<unsigned char>(c)));
    const long value = ok ? std::stol(digits, nullptr, hex ? 16 : 10) : -1;
    if (!ok || value < 0 || value > 0xFFFFFF) r.fail(v, path, "must be a colour 0xRRGGBB (got '" + text + "')");
    return static_cast<std::int32_t>(value);
}

void read_object_kinds(const Reader& r, const YAML::Node& list, WorldDef& w) {
    if (!list.IsDefined()) return;
    if (!list.IsSequence()) r.fail(list, "object_kinds", "must be a list of {name, shape, size_m or radius_m, mass_kg, ...}");
    if (list.size() > kMaxObjectKinds) r.fail(list, "object_kinds", "a world has at most " + std::to_string(kMaxObjectKinds) + " object kinds");
    std::unordered_map<std::string, std::size_t> first;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string p = "object_kinds[" + std::to_string(i) + "]";
        const YAML::Node n = list[i];
        r.only_keys(n, p, keys_of(object_kind_keys(), "object_kinds", {"name", "shape", "size_m", "colour"}));
        ObjectKindDef k;
        if (!n["name"].IsDefined()) r.fail(n, p + ".name", "missing");
        k.name = r.as<std::string>(n["name"], p + ".name");
        if (!is_plain_name(k.name) || k.name.size() > 64)
            r.fail(n["name"], p + ".name", "'" + k.name + "' must be 1 to 64 letters, digits, '_' or '-'");
        if (const auto [at, fresh] = first.emplace(k.name, i); !fresh)
            r.fail(n["name"], p + ".name", "'" + k.name + "' is used twice (object_kinds[" + std::to_string(at->second) + "] has it)");
        if (!n["shape"].IsDefined()) r.fail(n, p + ".shape", "missing (box or disc)");
        const std::string shape = r.as<std::string>(n["shape"], p + ".shape");
        if (shape != "box" && shape != "disc") r.fail(n["shape"], p + ".shape", "must be box or disc (got '" + shape + "')");
        k.shape = shape == "box" ? ObjectKindDef::Shape::Box : ObjectKindDef::Shape::Disc;
        if (k.shape == ObjectKindDef::Shape::Box) {
            if (n["radius_m"].IsDefined()) r.fail(n["radius_m"], p + ".radius_m", "goes with shape disc; a box gives size_m: [length, width]");
            if (!n["size_m"].IsDefined()) r.fail(n, p + ".size_m", "missing (a box needs [length_m, width_m])");
            const auto [length, width] = r.point(n["size_m"], p + ".size_m");
            for (const double side : {length, width})
                if (!(side >= 0.01 && side <= 100.0))
                    r.fail(n["size_m"], p + ".size_m", "each side must be from 0.01 to 100 m (got " + Reader::num(side) + ")");
            k.length_m = length;
            k.width_m = width;
        } else {
            if (n["size_m"].IsDefined()) r.fail(n["size_m"], p + ".size_m", "goes with shape box; a disc gives radius_m");
            if (!n["radius_m"].IsDefined()) r.fail(n, p + ".radius_m", "missing (a disc needs its radius)");
        }
        if (n["mass_kg"].IsDefined() && !(r.as<double>(n["mass_kg"], p + ".mass_kg") > 0.0))
            r.fail(n["mass_kg"], p + ".mass_kg", "must be > 0 (got " + Reader::num(r.as<double>(n["mass_kg"], p + ".mass_kg")) + ")");
        read_number_keys(r, n, "object_kinds", object_kind_keys(), k, p);
        if (n["colour"].IsDefined()) k.colour_rgb = read_colour(r, n["colour"], p + ".colour");
        w.object_kinds.push_back(std::move(k));
    }
}

void read_objects(const Reader& r, const YAML::Node& list, WorldDef& w, std::vector<YAML::Node>& marks) {
    if (!list.IsDefined()) return;
    if (!list.IsSequence()) r.fail(list, "objects", "must be a list of {kind, x_m, y_m, heading_deg}");
    if (list.size() > kMaxObjects) r.fail(list, "objects", "a world has at most " + std::to_string(kMaxObjects) + " objects");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string p = "objects[" + std::to_string(i) + "]";
        const YAML::Node n = list[i];
        r.only_keys(n, p, {"kind", "x_m", "y_m", "heading_deg"});
        if (!n["kind"].IsDefined()) r.fail(n, p + ".kind", "missing (a name from object_kinds)");
        const std::string kind = r.as<std::string>(n["kind"], p + ".kind");
        ObjectDef o;
        o.kind = -1;
        for (std::size_t k = 0; k < w.object_kinds.size(); ++k)
            if (w.object_kinds[k].name == kind) o.kind = static_cast<int>(k);
        if (o.kind < 0) r.fail(n["kind"], p + ".kind", "no object kind named '" + kind + "' (object_kinds names them)");
        if (!n["x_m"].IsDefined() || !n["y_m"].IsDefined()) r.fail(n, p, "needs x_m and y_m");
        o.start.x_m = r.as<double>(n["x_m"], p + ".x_m");
        o.start.y_m = r.as<double>(n["y_m"], p + ".y_m");
        o.start.yaw_rad = wrap_angle(deg_to_rad(r.get<double>(n, p, "heading_deg", 0.0)));
        const ObjectKindDef& def = w.object_kinds[static_cast<std::size_t>(o.kind)];
        bool inside = true;
        if (def.shape == ObjectKindDef::Shape::Disc) inside = inside_arena(w.arena, o.start.x_m, o.start.y_m, def.radius_m);
        for (const double sx : {-0.5, 0.5})
            for (const double sy : {-0.5, 0.5})
                if (def.shape == ObjectKindDef::Shape::Box) {
                    const Vec2 c = o.start.to_world({sx * def.length_m, sy * def.width_m});
                    inside = inside && inside_arena(w.arena, c.x(), c.y(), 0.0);
                }
        if (!inside) r.fail(n, p, "a " + kind + " at " + at_text(o.start.x_m, o.start.y_m) + " reaches outside " + arena_text(w.arena));
        w.objects.push_back(o);
        marks.push_back(n);
    }
}

void read_homes(const Reader& r, const YAML::Node& list, WorldDef& w) {
    if (!list.IsDefined()) return;
    if (!list.IsSequence()) r.fail(list, "homes", "must be a list of {x_min_m, x_max_m, y_min_m, y_max_m}");
    if (list.size() > kMaxHomes) r.fail(list, "homes", "a world has at most " + std::to_string(kMaxHomes) + " homes besides home");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string p = "homes[" + std::to_string(i) + "]";
        const YAML::Node n = list[i];
        r.only_keys(n, p, {"x_min_m", "x_max_m", "y_min_m", "y_max_m"});
        RectDef h;
        double* fields[] = {&h.x_min_m, &h.x_max_m, &h.y_min_m, &h.y_max_m};
        const char* names[] = {"x_min_m", "x_max_m", "y_min_m", "y_max_m"};
        for (int k = 0; k < 4; ++k) {
            if (!n[names[k]].IsDefined()) r.fail(n, p + "." + names[k], "missing");
            *fields[k] = r.as<double>(n[names[k]], p + "." + names[k]);
        }
        if (!(h.x_max_m > h.x_min_m)) r.fail(n, p, "x_max_m must be greater than x_min_m");
        if (!(h.y_max_m > h.y_min_m)) r.fail(n, p, "y_max_m must be greater than y_min_m");
        if (h.x_min_m < 0 || h.y_min_m < 0 || h.x_max_m > w.arena.width_m || h.y_max_m > w.arena.height_m)
            r.fail(n, p, "a home region must lie inside " + arena_text(w.arena));
        w.homes.push_back(h);
    }
}

}  // namespace

std::span<const NumberKey<ObjectKindDef>> object_kind_keys() { return kKindKeys; }

void read_obstacle_sections(const Reader& r, const YAML::Node& root, WorldDef& w, std::vector<YAML::Node>& object_marks) {
    read_obstacles(r, root["obstacles"], w);
    read_object_kinds(r, root["object_kinds"], w);
    if (root["objects"].IsDefined() && w.object_kinds.empty() && root["objects"].IsSequence() && root["objects"].size() > 0)
        r.fail(root["objects"], "objects", "no object_kinds: each object names its kind from that section");
    read_objects(r, root["objects"], w, object_marks);
    read_homes(r, root["homes"], w);
}

Footprint footprint_of(const ObjectKindDef& kind, const Pose2& pose) {
    Footprint f;
    f.at = pose.position();
    f.radius_m = kind.bound_radius_m();
    f.box = kind.shape == ObjectKindDef::Shape::Box;
    f.yaw_rad = pose.yaw_rad;
    f.half_length_m = kind.length_m / 2;
    f.half_width_m = kind.width_m / 2;
    return f;
}

namespace {

Vec2 nearest_in_box(const Footprint& b, const Vec2& p) {
    const Pose2 pose{b.at.x(), b.at.y(), b.yaw_rad};
    const Vec2 local = pose.to_local(p);
    return pose.to_world({std::clamp(local.x(), -b.half_length_m, b.half_length_m), std::clamp(local.y(), -b.half_width_m, b.half_width_m)});
}

// Separating axes: two boxes overlap unless one of their four edge normals parts them.
bool boxes_overlap(const Footprint& a, const Footprint& b) {
    const Footprint* boxes[] = {&a, &b};
    for (const Footprint* f : boxes)
        for (const double turn : {0.0, kPi / 2}) {
            const Vec2 axis{std::cos(f->yaw_rad + turn), std::sin(f->yaw_rad + turn)};
            double lo[2], hi[2];
            for (int k = 0; k < 2; ++k) {
                const Footprint& g = *boxes[k];
                const Vec2 u{std::cos(g.yaw_rad), std::sin(g.yaw_rad)}, v{-u.y(), u.x()};
                const double centre = g.at.dot(axis);
                const double reach = g.half_length_m * std::abs(u.dot(axis)) + g.half_width_m * std::abs(v.dot(axis));
                lo[k] = centre - reach;
                hi[k] = centre + reach;
            }
            if (hi[0] <= lo[1] || hi[1] <= lo[0]) return false;
        }
    return true;
}

}  // namespace

bool footprints_overlap(const Footprint& a, const Footprint& b) {
    if ((a.at - b.at).norm() >= a.radius_m + b.radius_m) return false;
    if (!a.box && !b.box) return true;
    if (a.box && b.box) return boxes_overlap(a, b);
    const Footprint& box = a.box ? a : b;
    const Footprint& disc = a.box ? b : a;
    return (nearest_in_box(box, disc.at) - disc.at).norm() < disc.radius_m;
}

}  // namespace troupe
