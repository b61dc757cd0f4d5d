#include "world_loader.hpp"

#include "channel_prefix.hpp"
#include "device_sections.hpp"
#include "event_loader.hpp"
#include "floor_plan_section.hpp"
#include "obstacle_sections.hpp"
#include "plain_name.hpp"
#include "stage_world.hpp"
#include "world_keys.hpp"
#include "floor_plan.hpp"
#include "polygon.hpp"
#include "strict_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

namespace troupe {

namespace {

using Reader = StrictYamlReader<WorldFileError>;

constexpr long long kMaxFiducialId = 2147483647;  // an int32_t on the wire
constexpr std::size_t kMaxBeacons = 4096;           // each is 12 bytes of every GEOMETRY message


RectDef read_rect(const Reader& r, const YAML::Node& n, const std::string& path) {
    r.only_keys(n, path, {"x_min_m", "x_max_m", "y_min_m", "y_max_m", "columns", "rows"});
    RectDef rect;
    auto need = [&](const char* key) {
        if (!n[key].IsDefined()) r.fail(n, Reader::join(path, key), "missing");
        return r.as<double>(n[key], Reader::join(path, key));
    };
    rect.x_min_m = need("x_min_m");
    rect.x_max_m = need("x_max_m");
    rect.y_min_m = need("y_min_m");
    rect.y_max_m = need("y_max_m");
    if (!(rect.x_max_m > rect.x_min_m)) r.fail(n, path, "x_max_m must be greater than x_min_m");
    if (!(rect.y_max_m > rect.y_min_m)) r.fail(n, path, "y_max_m must be greater than y_min_m");
    return rect;
}

void require_inside(const Reader& r, const YAML::Node& n, const std::string& path, const ArenaDef& arena, double x,
                    double y, double margin) {
    if (x - margin < 0.0 || x + margin > arena.width_m || y - margin < 0.0 || y + margin > arena.height_m)
        r.fail(n, path, "(" + Reader::num(x) + ", " + Reader::num(y) + ") with radius " + Reader::num(margin) +
                            " m lies outside the " + Reader::num(arena.width_m) + " x " + Reader::num(arena.height_m) + " m arena");
}

// A beacon's id or a robot's fiducial_id: a whole number from 1 (0 when absent: the robot's default).
int read_fiducial_id(const Reader& r, const YAML::Node& v, const std::string& path) {
    if (!v.IsDefined()) return 0;
    const auto id = r.as<long long>(v, path);
    if (id < 1 || id > kMaxFiducialId)
        r.fail(v, path, "must be a whole number from 1 to " + std::to_string(kMaxFiducialId) + " (got " + std::to_string(id) + ")");
    return static_cast<int>(id);
}

void read_pucks(const Reader& r, const YAML::Node& n, WorldDef& w, std::vector<YAML::Node>& marks) {
    const std::string path = "pucks";
    r.only_keys(n, path, keys_of(world_number_keys(), "pucks", {"grid", "counts", "shuffle_seed", "list"}));
    read_number_keys(r, n, "pucks", world_number_keys(), w);

    if (n["list"].IsDefined() && n["grid"].IsDefined()) r.fail(n, path, "give either grid (with counts) or list, not both");
    if (const YAML::Node grid = n["grid"]; grid.IsDefined()) {
        const RectDef region = read_rect(r, grid, "pucks.grid");
        const int columns = r.positive_int(grid, "pucks.grid", "columns", 6);
        const int rows = r.positive_int(grid, "pucks.grid", "rows", 4);
        if (columns > 1000 || rows > 1000) r.fail(grid, "pucks.grid", "columns and rows must be from 1 to 1000");
        const YAML::Node counts = n["counts"];
        if (!counts.IsDefined()) r.fail(n, path, "a grid needs counts: {red: N, green: N, blue: N}");
        r.only_keys(counts, "pucks.counts", {"red", "green", "blue"});
        std::array<int, kColourCount> c{};
        std::int64_t total = 0;  // three counts of up to 2^31 - 1 each: their sum needs 64 bits
        for (Colour colour : kColours) {
            const std::string key(name_of(colour));
            c[index_of(colour)] = r.get<int>(counts, "pucks.counts", key.c_str(), 0);
            if (c[index_of(colour)] < 0)
                r.fail(counts[key], "pucks.counts." + key, "must be >= 0 (got " + std::to_string(c[index_of(colour)]) + ")");
            total += c[index_of(colour)];
        }
        if (total > std::int64_t{columns} * rows)
            r.fail(grid, "pucks.grid", std::to_string(total) + " pucks (pucks.counts) do not fit " + std::to_string(columns) +
                                           " x " + std::to_string(rows) + " cells");
        const auto seed = r.get<std::uint64_t>(n, path, "shuffle_seed", 1);
        w.pucks = lay_out_puck_grid(region, columns, rows, c, seed);
        marks.assign(w.pucks.size(), grid);
    } else if (const YAML::Node list = n["list"]; list.IsDefined()) {
        if (n["counts"].IsDefined()) r.fail(n["counts"], "pucks.counts", "counts go with grid; a list gives each puck's colour");
        if (!list.IsSequence()) r.fail(list, "pucks.list", "must be a list of {x_m, y_m, colour}");
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string p = "pucks.list[" + std::to_string(i) + "]";
            r.only_keys(list[i], p, {"x_m", "y_m", "colour"});
            PuckDef puck;
            puck.x_m = r.get<double>(list[i], p, "x_m", kNoHit);
            puck.y_m = r.get<double>(list[i], p, "y_m", kNoHit);
            if (!std::isfinite(puck.x_m) || !std::isfinite(puck.y_m)) r.fail(list[i], p, "needs x_m and y_m");
            const std::string colour = r.get<std::string>(list[i], p, "colour", "");
            const auto c = colour_from_name(colour);
            if (!c) r.fail(list[i]["colour"], p + ".colour", "must be red, green or blue (got '" + colour + "')");
            puck.colour = *c;
            w.pucks.push_back(puck);
            marks.push_back(list[i]);
        }
    }
}

// robot_models: [{name, <the robot section's keys>, devices: [...]}], each a kind of robot a robot may name.
void read_robot_models(const Reader& r, const YAML::Node& list, WorldDef& w) {
    if (!list.IsDefined()) return;
    if (!list.IsSequence()) r.fail(list, "robot_models", "must be a list of {name, radius_m, ..., devices: [...]}");
    if (list.size() > 1024) r.fail(list, "robot_models", "a world has at most 1024 robot models");
    std::unordered_set<std::string> names{kDefaultModelName};
    std::size_t cones = 0;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string p = "robot_models[" + std::to_string(i) + "]";
        const YAML::Node n = list[i];
        r.only_keys(n, p, keys_of(world_number_keys(), "robot", {"name", "devices"}));
        RobotModel m;
        m.name = r.get<std::string>(n, p, "name", "");
        if (m.name.empty()) r.fail(n, p + ".name", "missing");
        if (!is_plain_name(m.name) || m.name.size() > 64)
            r.fail(n["name"], p + ".name", "'" + m.name + "' must be 1 to 64 letters, digits, '_' or '-'");
        if (!names.insert(m.name).second)
            r.fail(n["name"], p + ".name", "'" + m.name + "' is used twice" + (m.name == kDefaultModelName ? " (it is the model of the robot section)" : ""));
        WorldDef body;  // the body's keys are the robot section's, with its defaults
        read_number_keys(r, n, "robot", world_number_keys(), body, p);
        m.body = body.robot_model;
        m.devices = read_devices(r, n["devices"], p + ".devices");
        cones += cone_count(m.devices);
        if (cones > kMaxConesPerWorld)
            r.fail(n, p, "a world's robot models may have at most " + std::to_string(kMaxConesPerWorld) +
                             " beams, segments and devices together (" + std::to_string(cones) + " by here)");
        w.robot_models.push_back(std::move(m));
    }
}

void read_robots(const Reader& r, const YAML::Node& root, WorldDef& w, std::vector<YAML::Node>& marks) {
    if (const YAML::Node m = root["robot"]; m.IsDefined()) {
        r.only_keys(m, "robot", keys_of(world_number_keys(), "robot"));
        read_number_keys(r, m, "robot", world_number_keys(), w);
    }
    read_robot_models(r, root["robot_models"], w);
    const YAML::Node list = root["robots"];
    if (!list.IsDefined()) return;
    if (!list.IsSequence()) r.fail(list, "robots", "must be a list of {name, x_m, y_m, heading_deg}");
    std::unordered_set<std::string> names;  // a hash set: a world of a million robots loads in linear time
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string p = "robots[" + std::to_string(i) + "]";
        r.only_keys(list[i], p, {"name", "x_m", "y_m", "heading_deg", "model", "fiducial_id"});
        RobotDef robot;
        robot.name = r.get<std::string>(list[i], p, "name", "");
        if (robot.name.empty()) r.fail(list[i], p + ".name", "missing");
        check_robot_name(r, list[i]["name"], p + ".name", robot.name);
        if (!names.insert(robot.name).second) r.fail(list[i]["name"], p + ".name", "'" + robot.name + "' is used twice");
        if (!list[i]["x_m"].IsDefined() || !list[i]["y_m"].IsDefined()) r.fail(list[i], p, "needs x_m and y_m");
        robot.start.x_m = r.get<double>(list[i], p, "x_m", 0.0);
        robot.start.y_m = r.get<double>(list[i], p, "y_m", 0.0);
        robot.start.yaw_rad = wrap_angle(deg_to_rad(r.get<double>(list[i], p, "heading_deg", 0.0)));
        if (const YAML::Node model = list[i]["model"]; model.IsDefined()) {
            const std::string name = r.as<std::string>(model, p + ".model");
            robot.model = w.model_index(name);
            if (robot.model < 0) r.fail(model, p + ".model", "no robot model named '" + name + "' (robot_models names them; 'default' is the robot section's)");
        }
        robot.fiducial_id = read_fiducial_id(r, list[i]["fiducial_id"], p + ".fiducial_id");
        w.robots.push_back(robot);
        marks.push_back(list[i]);
    }
}

// Two robots of the file that a fiducial finder would read as the same id (explicit or index + 1).
void check_robot_fiducial_ids(const Reader& r, const WorldDef& w, const std::vector<YAML::Node>& marks) {
    std::unordered_map<int, std::size_t> first;
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
        const int id = fiducial_id_of(w.robots[i], static_cast<int>(i));
        const auto [at, fresh] = first.emplace(id, i);
        if (fresh) continue;
        const YAML::Node mark = marks[i]["fiducial_id"].IsDefined() ? marks[i]["fiducial_id"] : marks[i];
        r.fail(mark, "robots[" + std::to_string(i) + "].fiducial_id",
               std::to_string(id) + " is also robots[" + std::to_string(at->second) + "]'s (" + w.robots[at->second].name +
                   "); without fiducial_id a robot's is its index + 1");
    }
}

// beacons: [{id, x_m, y_m}]: markers without a body that fiducial finders see (core/beacon.hpp).
void read_beacons(const Reader& r, const YAML::Node& list, WorldDef& w) {
    if (!list.IsDefined()) return;
    if (!list.IsSequence()) r.fail(list, "beacons", "must be a list of {id, x_m, y_m}");
    if (list.size() > kMaxBeacons) r.fail(list, "beacons", "a world has at most " + std::to_string(kMaxBeacons) + " beacons");
    std::unordered_map<int, std::size_t> first;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string p = "beacons[" + std::to_string(i) + "]";
        const YAML::Node n = list[i];
        r.only_keys(n, p, {"id", "x_m", "y_m"});
        if (!n["id"].IsDefined()) r.fail(n, p + ".id", "missing (a whole number from 1)");
        if (!n["x_m"].IsDefined() || !n["y_m"].IsDefined()) r.fail(n, p, "needs x_m and y_m");
        BeaconDef b;
        b.id = read_fiducial_id(r, n["id"], p + ".id");
        b.x_m = r.get<double>(n, p, "x_m", 0.0);
        b.y_m = r.get<double>(n, p, "y_m", 0.0);
        require_inside(r, n, p, w.arena, b.x_m, b.y_m, 0.0);
        if (const auto [at, fresh] = first.emplace(b.id, i); !fresh)
            r.fail(n["id"], p + ".id", std::to_string(b.id) + " is used twice (beacons[" + std::to_string(at->second) + "] has it)");
        w.beacons.push_back(b);
    }
}

// No body starts on a static obstacle (a movable object counts as the disc that holds it).
// Obstacles' bounding boxes go into a hash grid of 1 m cells or wider, so the check stays
// about linear; one that spans more than 256 cells is tested against every body instead.
template <typename Body>
void check_clear_of_obstacles(const Reader& r, const std::vector<ObstacleDef>& obstacles, const std::vector<Body>& bodies) {
    double widest_m = 0.0;
    for (const Body& b : bodies) widest_m = std::max(widest_m, b.radius);
    const double cell_m = std::max(1.0, 2 * widest_m);
    auto cell_of = [&](double v) { return static_cast<std::int64_t>(std::floor(v / cell_m)); };
    auto cell_key = [](std::int64_t cx, std::int64_t cy) { return static_cast<std::uint64_t>(cx) << 32 | static_cast<std::uint32_t>(cy); };
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
    std::vector<std::size_t> big;
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
        const ObstacleDef& o = obstacles[k];
        double x0 = o.centre.x() - o.radius_m, x1 = o.centre.x() + o.radius_m, y0 = o.centre.y() - o.radius_m, y1 = o.centre.y() + o.radius_m;
        if (o.shape == ObstacleDef::Shape::Polygon) {
            x0 = y0 = kNoHit;
            x1 = y1 = -kNoHit;
            for (const Vec2& v : o.vertices) {
                x0 = std::min(x0, v.x()), x1 = std::max(x1, v.x());
                y0 = std::min(y0, v.y()), y1 = std::max(y1, v.y());
            }
        }
        const std::int64_t cx0 = cell_of(x0), cx1 = cell_of(x1), cy0 = cell_of(y0), cy1 = cell_of(y1);
        if ((cx1 - cx0 + 1) * (cy1 - cy0 + 1) > 256) {
            big.push_back(k);
            continue;
        }
        for (std::int64_t cx = cx0; cx <= cx1; ++cx)
            for (std::int64_t cy = cy0; cy <= cy1; ++cy) cells[cell_key(cx, cy)].push_back(k);
    }
    // Obstacles piled over one another (or many wide ones) could still make this quadratic: bounded.
    constexpr std::uint64_t kMaxTests = 50'000'000;
    std::uint64_t tests = 0;
    auto meets = [&](const Body& b, std::size_t k) {
        if (++tests > kMaxTests)
            r.fail(b.mark, b.what, "the obstacles lie so thick over one another that checking the bodies against them takes more than " +
                                       std::to_string(kMaxTests) + " tests");
        const ObstacleDef& o = obstacles[k];
        const bool hit = o.shape == ObstacleDef::Shape::Circle ? (o.centre - b.at).norm() < b.radius + o.radius_m
                                                               : disc_meets_polygon(o.vertices, b.at, b.radius);
        if (hit) r.fail(b.mark, b.what, "at (" + Reader::num(b.at.x()) + ", " + Reader::num(b.at.y()) + ") overlaps obstacles[" +
                                            std::to_string(k) + "]");
    };
    for (const Body& b : bodies) {
        for (const std::size_t k : big) meets(b, k);
        const std::int64_t cx = cell_of(b.at.x()), cy = cell_of(b.at.y());
        for (std::int64_t dx = -1; dx <= 1; ++dx)
            for (std::int64_t dy = -1; dy <= 1; ++dy)
                if (const auto near = cells.find(cell_key(cx + dx, cy + dy)); near != cells.end())
                    for (const std::size_t k : near->second) meets(b, k);
    }
}

void check_placement(const Reader& r, const WorldDef& w, const std::vector<YAML::Node>& puck_marks,
                     const std::vector<YAML::Node>& robot_marks, const std::vector<YAML::Node>& object_marks) {
    struct Body { Vec2 at; double radius; std::string what; YAML::Node mark; Footprint shape{}; };
    std::vector<Body> bodies;
    std::vector<double> model_radius;
    for (const RobotModel& m : w.models()) model_radius.push_back(m.body.radius_m);
    const double widest_robot = *std::max_element(model_radius.begin(), model_radius.end());
    for (std::size_t i = 0; i < w.robots.size(); ++i)
        bodies.push_back({w.robots[i].start.position(), model_radius[static_cast<std::size_t>(w.robots[i].model)],
                          "robots[" + std::to_string(i) + "] (" + w.robots[i].name + ")", robot_marks[i]});
    for (std::size_t i = 0; i < w.pucks.size(); ++i)
        bodies.push_back({{w.pucks[i].x_m, w.pucks[i].y_m}, w.puck_model.radius_m, "pucks[" + std::to_string(i) + "]", puck_marks[i]});
    for (const Body& b : bodies) require_inside(r, b.mark, b.what, w.arena, b.at.x(), b.at.y(), b.radius);
    double widest_object = 0.0;  // movable objects (their footprint is a box or a disc; the loader saw them inside)
    for (std::size_t i = 0; i < w.objects.size(); ++i) {
        const ObjectKindDef& kind = w.object_kinds[static_cast<std::size_t>(w.objects[i].kind)];
        const Footprint f = footprint_of(kind, w.objects[i].start);
        widest_object = std::max(widest_object, f.radius_m);
        bodies.push_back({f.at, f.radius_m, "objects[" + std::to_string(i) + "] (a " + kind.name + ")", object_marks[i], f});
    }
    for (Body& b : bodies)
        if (b.shape.radius_m == 0.0) b.shape = Footprint{b.at, b.radius};
    if (w.floor_plan)
        for (const Body& b : bodies)
            if (disc_meets_plan(*w.floor_plan, b.at, b.radius))
                r.fail(b.mark, b.what, "at (" + Reader::num(b.at.x()) + ", " + Reader::num(b.at.y()) + ") overlaps a wall of the floor plan");
    if (!w.obstacles.empty()) check_clear_of_obstacles(r, w.obstacles, bodies);
    // A hash grid of cells as wide as the widest body: two bodies that overlap lie in the same or
    // neighbouring cells, so the check is linear however the bodies lie (a long start line at one x too).
    const double cell_m = std::max({widest_robot, w.puck_model.radius_m, widest_object}) * 2;
    auto cell_key = [](std::int64_t cx, std::int64_t cy) { return static_cast<std::uint64_t>(cx) << 32 | static_cast<std::uint32_t>(cy); };
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
        const Body& q = bodies[i];
        const auto cx = static_cast<std::int64_t>(std::floor(q.at.x() / cell_m));
        const auto cy = static_cast<std::int64_t>(std::floor(q.at.y() / cell_m));
        for (std::int64_t dx = -1; dx <= 1; ++dx)
            for (std::int64_t dy = -1; dy <= 1; ++dy) {
                const auto near = cells.find(cell_key(cx + dx, cy + dy));
                if (near == cells.end()) continue;
                for (const std::size_t j : near->second)
                    if (footprints_overlap(bodies[j].shape, q.shape)) r.fail(q.mark, q.what, "overlaps " + bodies[j].what);
            }
        cells[cell_key(cx, cy)].push_back(i);
    }
}

WorldDef read_world(const YAML::Node& root, const Reader& r, const std::string& world_path) {
    WorldDef w;
    if (!root.IsMap()) r.fail(root, "(top level)", "a world file is a mapping of keys (see docs/WORLDS.md)");
    r.only_keys(root, "", {"name", "time_step_s", "time_limit_s", "physics_substeps", "arena", "walls", "home", "pucks",
                           "robot", "robot_models", "robots", "laser", "camera", "gripper", "events", "beacons", "floor_plan",
                           "obstacles", "object_kinds", "objects", "homes"});
    w.name = r.get<std::string>(root, "", "name", w.name);
    if (w.name.size() > kMaxWorldNameBytes)
        r.fail(root["name"], "name", "is " + std::to_string(w.name.size()) + " bytes; a world's name has at most " +
                                         std::to_string(kMaxWorldNameBytes) + " (it goes into every GEOMETRY message)");
    read_number_keys(r, root, "", world_number_keys(), w);

    // A floor plan first: without an arena, the arena is the plan's extent (origin + size).
    if (const YAML::Node plan = root["floor_plan"]; plan.IsDefined()) w.floor_plan = read_floor_plan(r, plan, world_path);
    const YAML::Node arena = root["arena"];
    if (arena.IsDefined() || !w.floor_plan) {
        if (!arena.IsDefined()) r.fail(root, "arena", "missing (arena: {width_m: W, height_m: H})");
        r.only_keys(arena, "arena", keys_of(world_number_keys(), "arena"));
        for (const char* k : {"width_m", "height_m"})
            if (!arena[k].IsDefined()) r.fail(arena, std::string("arena.") + k, "missing");
        read_number_keys(r, arena, "arena", world_number_keys(), w);
    } else {
        const RectDef extent = plan_extent(*w.floor_plan);
        if (!(extent.x_max_m > 0.0 && extent.y_max_m > 0.0))
            r.fail(root["floor_plan"], "arena", "missing, and the floor plan lies wholly below or left of the origin (give arena)");
        w.arena.width_m = extent.x_max_m;
        w.arena.height_m = extent.y_max_m;
        for (const double side : {w.arena.width_m, w.arena.height_m})
            if (side < 0.5 || side > 1000.0)
                r.fail(root["floor_plan"], "arena", "missing, and the floor plan's extent gives a " + Reader::num(w.arena.width_m) +
                                                        " x " + Reader::num(w.arena.height_m) + " m arena; each side must be 0.5 to 1000 m (give arena)");
    }
    if (w.floor_plan) {
        const RectDef extent = plan_extent(*w.floor_plan);
        const double slack = 1e-9 * std::max(w.arena.width_m, w.arena.height_m);
        if (extent.x_min_m < -slack || extent.y_min_m < -slack || extent.x_max_m > w.arena.width_m + slack ||
            extent.y_max_m > w.arena.height_m + slack)
            r.fail(root["floor_plan"], "floor_plan", "spans x " + Reader::num(extent.x_min_m) + ".." + Reader::num(extent.x_max_m) +
                                                      ", y " + Reader::num(extent.y_min_m) + ".." + Reader::num(extent.y_max_m) +
                                                      " m: it must lie inside the " + Reader::num(w.arena.width_m) + " x " +
                                                      Reader::num(w.arena.height_m) + " m arena (origin_m + size_m)");
    }

    if (const YAML::Node walls = root["walls"]; walls.IsDefined()) {
        if (!walls.IsSequence()) r.fail(walls, "walls", "must be a list of {from: [x, y], to: [x, y]}");
        for (std::size_t i = 0; i < walls.size(); ++i) {
            const std::string p = "walls[" + std::to_string(i) + "]";
            r.only_keys(walls[i], p, {"from", "to"});
            const auto [fx, fy] = r.point(walls[i]["from"], p + ".from");
            const auto [tx, ty] = r.point(walls[i]["to"], p + ".to");
            WallDef wall{{fx, fy}, {tx, ty}};
            for (const Vec2& end : {wall.from, wall.to}) require_inside(r, walls[i], p, w.arena, end.x(), end.y(), 0.0);
            if ((wall.to - wall.from).norm() <= 0.0) r.fail(walls[i], p, "has zero length");
            w.walls.push_back(wall);
        }
    }

    const YAML::Node home = root["home"];
    if (!home.IsDefined()) r.fail(root, "home", "missing (home: {x_min_m, x_max_m, y_min_m, y_max_m})");
    w.home = read_rect(r, home, "home");
    if (home["columns"].IsDefined() || home["rows"].IsDefined()) r.fail(home, "home", "columns and rows belong to pucks.grid");
    if (w.home.x_min_m < 0 || w.home.y_min_m < 0 || w.home.x_max_m > w.arena.width_m || w.home.y_max_m > w.arena.height_m)
        r.fail(home, "home", "the home region must lie inside the arena");

    std::vector<YAML::Node> puck_marks, robot_marks;
    if (const YAML::Node pucks = root["pucks"]; pucks.IsDefined()) read_pucks(r, pucks, w, puck_marks);
    read_robots(r, root, w, robot_marks);
    check_robot_fiducial_ids(r, w, robot_marks);
    read_beacons(r, root["beacons"], w);
    std::vector<YAML::Node> object_marks;
    read_obstacle_sections(r, root, w, object_marks);

    if (const YAML::Node n = root["laser"]; n.IsDefined()) {
        r.only_keys(n, "laser", keys_of(world_number_keys(), "laser"));
        read_number_keys(r, n, "laser", world_number_keys(), w);
    }
    if (const YAML::Node n = root["camera"]; n.IsDefined()) {
        r.only_keys(n, "camera", keys_of(world_number_keys(), "camera", {"occlusion"}));
        read_number_keys(r, n, "camera", world_number_keys(), w);
        w.camera.occlusion = r.get<bool>(n, "camera", "occlusion", w.camera.occlusion);
    }
    if (const YAML::Node n = root["gripper"]; n.IsDefined()) {
        r.only_keys(n, "gripper", keys_of(world_number_keys(), "gripper"));
        read_number_keys(r, n, "gripper", world_number_keys(), w);
    }
    check_placement(r, w, puck_marks, robot_marks, object_marks);
    w.events = read_events(r, root["events"], w, "world");
    return w;
}

}  // namespace

WorldDef load_world_text(const std::string& yaml_text, const std::string& name) {
    return guard_yaml<WorldFileError>(name, [&] { return read_world(parse_strict_yaml<WorldFileError>(yaml_text, name), Reader(name), name); });
}

WorldDef load_world_file(const std::string& path) {
    if (is_stage_world_path(path)) return load_stage_world_file(path);  // a Stage world, converted in memory (docs/STAGE.md)
    return load_world_text(read_config_file<WorldFileError>(path, "world file"), path);
}

}  // namespace troupe
