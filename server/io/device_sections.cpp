#include "device_sections.hpp"

#include "number_keys.hpp"
#include "world_keys.hpp"
#include "world_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>

namespace troupe {

namespace {

using Reader = StrictYamlReader<WorldFileError>;

// `pose: [x_m, y_m, yaw_deg]` on the body; absent: at the body's centre, facing ahead.
DeviceMount read_mount(const Reader& r, const YAML::Node& n, const std::string& path) {
    const YAML::Node v = n["pose"];
    if (!v.IsDefined()) return {};
    if (!v.IsSequence() || v.size() != 3) r.fail(v, path + ".pose", "must be [x_m, y_m, yaw_deg] on the body");
    DeviceMount m{r.as<double>(v[0], path + ".pose[0]"), r.as<double>(v[1], path + ".pose[1]"), r.as<double>(v[2], path + ".pose[2]")};
    if (std::abs(m.x_m) > 10.0 || std::abs(m.y_m) > 10.0) r.fail(v, path + ".pose", "x_m and y_m must be within 10 m of the body's centre");
    if (std::abs(m.yaw_deg) > 360.0) r.fail(v, path + ".pose", "yaw_deg must be from -360 to 360");
    return m;
}

template <class Def>
void at_most_one(const Reader& r, const YAML::Node& n, const std::string& path, const std::optional<Def>& slot, std::string_view type) {
    if (slot) r.fail(n, path, "a model has at most one " + std::string(type) + " (it is robot_data_t's " + std::string(type) + ")");
}

// The study's three devices read the keys of the world's own sections: one table for both.
std::vector<std::string> world_section_keys(std::string_view section) { return keys_of(world_number_keys(), section); }

void read_laser(const Reader& r, const YAML::Node& n, const std::string& path, DeviceDefs& out) {
    at_most_one(r, n, path, out.laser, "laser");
    WorldDef w;
    read_number_keys(r, n, "laser", world_number_keys(), w, path);
    w.laser.mount = read_mount(r, n, path);
    out.laser = w.laser;
}

void read_blobfinder(const Reader& r, const YAML::Node& n, const std::string& path, DeviceDefs& out) {
    at_most_one(r, n, path, out.blobfinder, "blobfinder");
    WorldDef w;
    read_number_keys(r, n, "camera", world_number_keys(), w, path);
    w.camera.occlusion = r.get<bool>(n, path, "occlusion", w.camera.occlusion);
    w.camera.mount = read_mount(r, n, path);
    out.blobfinder = w.camera;
}

void read_gripper(const Reader& r, const YAML::Node& n, const std::string& path, DeviceDefs& out) {
    at_most_one(r, n, path, out.gripper, "gripper");
    if (n["pose"].IsDefined()) r.fail(n["pose"], path + ".pose", "a gripper sits at the front of the body: it takes no pose");
    WorldDef w;
    read_number_keys(r, n, "gripper", world_number_keys(), w, path);
    out.gripper = w.gripper;
}


// A ranger's beams: `beams: [[x_m, y_m, yaw_deg], ...]` in the device's frame, or a ring facing
// outwards: `ring: {count: N, radius_m: R, first_deg: A}` (evenly around) or
// `ring: {bearings_deg: [...], radius_m: R}` (a Pioneer's front array).
std::vector<DeviceMount> read_beams(const Reader& r, const YAML::Node& n, const std::string& path) {
    const YAML::Node beams = n["beams"], ring = n["ring"];
    if (beams.IsDefined() == ring.IsDefined()) r.fail(n, path, "a ranger needs either beams: [[x_m, y_m, yaw_deg], ...] or ring: {count: N, radius_m: R} (one of them)");
    std::vector<DeviceMount> out;
    if (beams.IsDefined()) {
        if (!beams.IsSequence() || beams.size() == 0) r.fail(beams, path + ".beams", "must be a list of [x_m, y_m, yaw_deg], at least one");
        if (beams.size() > 1024) r.fail(beams, path + ".beams", "a ranger has at most 1024 beams");
        for (std::size_t i = 0; i < beams.size(); ++i) {
            const std::string p = path + ".beams[" + std::to_string(i) + "]";
            const YAML::Node b = beams[i];
            if (!b.IsSequence() || b.size() != 3) r.fail(b, p, "must be [x_m, y_m, yaw_deg] in the device's frame");
            DeviceMount m{r.as<double>(b[0], p + "[0]"), r.as<double>(b[1], p + "[1]"), r.as<double>(b[2], p + "[2]")};
            if (std::abs(m.x_m) > 10.0 || std::abs(m.y_m) > 10.0) r.fail(b, p, "x_m and y_m must be within 10 m of the device");
            if (std::abs(m.yaw_deg) > 360.0) r.fail(b, p, "yaw_deg must be from -360 to 360");
            out.push_back(m);
        }
        return out;
    }
    const std::string p = path + ".ring";
    r.only_keys(ring, p, {"count", "radius_m", "first_deg", "bearings_deg"});
    const double radius = r.get<double>(ring, p, "radius_m", 0.0);
    if (!(radius >= 0.0 && radius <= 10.0)) r.fail(ring["radius_m"], p + ".radius_m", "must be from 0 to 10 m");
    const YAML::Node bearings = ring["bearings_deg"];
    if (bearings.IsDefined() == ring["count"].IsDefined()) r.fail(ring, p, "give either count (evenly around) or bearings_deg: [...] (one of them)");
    if (bearings.IsDefined()) {
        if (ring["first_deg"].IsDefined()) r.fail(ring["first_deg"], p + ".first_deg", "goes with count, not with bearings_deg");
        if (!bearings.IsSequence() || bearings.size() == 0 || bearings.size() > 1024)
            r.fail(bearings, p + ".bearings_deg", "must be a list of 1 to 1024 bearings, degrees");
        std::vector<double> deg;
        for (std::size_t i = 0; i < bearings.size(); ++i) {
            const std::string q = p + ".bearings_deg[" + std::to_string(i) + "]";
            deg.push_back(r.as<double>(bearings[i], q));
            if (std::abs(deg.back()) > 360.0) r.fail(bearings[i], q, "must be from -360 to 360");
        }
        return ring_beams(deg, radius);
    }
    const int count = r.get<int>(ring, p, "count", 0);
    if (count < 1 || count > 1024) r.fail(ring["count"], p + ".count", "must be from 1 to 1024 (got " + std::to_string(count) + ")");
    const double first = r.get<double>(ring, p, "first_deg", 0.0);
    if (std::abs(first) > 360.0) r.fail(ring["first_deg"], p + ".first_deg", "must be from -360 to 360");
    return ring_beams(count, radius, first);
}

void read_ranger(const Reader& r, const YAML::Node& n, const std::string& path, DeviceDefs& out) {
    RangerDef d;
    read_number_keys(r, n, "", ranger_keys(), d, path);
    if (!(d.min_range_m < d.max_range_m)) r.fail(n, path + ".min_range_m", "must be less than max_range_m (" + Reader::num(d.max_range_m) + ")");
    d.sees_pucks = r.get<bool>(n, path, "sees_pucks", d.sees_pucks);
    d.beams = read_beams(r, n, path);
    d.mount = read_mount(r, n, path);
    out.rangers.push_back(std::move(d));
}

// A bumper's arcs: `segments: [[start_deg, end_deg], ...]` or `count: N` (evenly around, the first centred ahead).
void read_bumper(const Reader& r, const YAML::Node& n, const std::string& path, DeviceDefs& out) {
    if (n["pose"].IsDefined()) r.fail(n["pose"], path + ".pose", "a bumper lies on the body's edge: its segments give where; it takes no pose");
    BumperDef d;
    read_number_keys(r, n, "", bumper_keys(), d, path);
    const YAML::Node segments = n["segments"], count = n["count"];
    if (segments.IsDefined() == count.IsDefined()) r.fail(n, path, "a bumper needs either segments: [[start_deg, end_deg], ...] or count: N (one of them)");
    if (count.IsDefined()) {
        const int c = r.as<int>(count, path + ".count");
        if (c < 1 || c > 360) r.fail(count, path + ".count", "must be from 1 to 360 (got " + std::to_string(c) + ")");
        d.segments = even_segments(c);
    } else {
        if (!segments.IsSequence() || segments.size() == 0 || segments.size() > 360)
            r.fail(segments, path + ".segments", "must be a list of 1 to 360 arcs [start_deg, end_deg]");
        for (std::size_t i = 0; i < segments.size(); ++i) {
            const std::string p = path + ".segments[" + std::to_string(i) + "]";
            const YAML::Node s = segments[i];
            if (!s.IsSequence() || s.size() != 2) r.fail(s, p, "must be [start_deg, end_deg], counter-clockwise from the heading");
            const BumperSegment seg{r.as<double>(s[0], p + "[0]"), r.as<double>(s[1], p + "[1]")};
            if (std::abs(seg.start_deg) > 360.0 || std::abs(seg.end_deg) > 720.0) r.fail(s, p, "start_deg must be from -360 to 360 and end_deg from -720 to 720");
            if (!(seg.end_deg > seg.start_deg) || seg.end_deg - seg.start_deg > 360.0)
                r.fail(s, p, "end_deg must be greater than start_deg, by at most 360 (got [" + Reader::num(seg.start_deg) + ", " + Reader::num(seg.end_deg) + "])");
            d.segments.push_back(seg);
        }
    }
    out.bumpers.push_back(std::move(d));
}

// A fiducial finder: its own key rows (devices/fiducial.cpp); a model may carry several.
void read_fiducial(const Reader& r, const YAML::Node& n, const std::string& path, DeviceDefs& out) {
    FiducialDef f;
    read_number_keys(r, n, "", fiducial_keys(), f, path);
    f.occlusion = r.get<bool>(n, path, "occlusion", f.occlusion);
    if (!(f.min_range_m < f.max_range_m))
        r.fail(n["min_range_m"].IsDefined() ? n["min_range_m"] : n, path + ".min_range_m",
               "must be less than max_range_m (" + Reader::num(f.min_range_m) + " >= " + Reader::num(f.max_range_m) + ")");
    f.mount = read_mount(r, n, path);
    out.fiducials.push_back(f);
}

const DeviceSection kSections[] = {
    {"laser", "a planar laser scanner (robot_data_t.laser); the keys of the world's laser section", read_laser,
     [] { return world_section_keys("laser"); }},
    {"blobfinder", "a colour camera reporting puck blobs (robot_data_t.blobfinder); the keys of the camera section",
     read_blobfinder, [] { auto k = world_section_keys("camera"); k.emplace_back("occlusion"); return k; }},
    {"gripper", "a two-degree-of-freedom gripper at the front (robot_data_t.gripper); the keys of the gripper section",
     read_gripper, [] { return world_section_keys("gripper"); }},
    {"ranger", "range beams at poses on the body: a sonar or IR ring, or a fan (robot_data_t.rangers)", read_ranger,
     [] { return keys_of(ranger_keys(), "", {"beams", "ring", "sees_pucks"}); }},
    {"bumper", "contact switches on arcs of the body's edge (robot_data_t.bumpers)", read_bumper,
     [] { return keys_of(bumper_keys(), "", {"segments", "count"}); }},
    {"fiducial", "a fiducial finder reporting beacons and robots by id (robot_data_t.fiducials)", read_fiducial,
     [] { return keys_of(fiducial_keys(), "", {"occlusion"}); }},
};

}  // namespace

std::span<const DeviceSection> device_sections() { return kSections; }

const DeviceSection* find_device_section(std::string_view type) {
    for (const DeviceSection& s : kSections)
        if (s.type == type) return &s;
    return nullptr;
}

std::size_t cone_count(const DeviceDefs& d) {
    std::size_t n = (d.laser ? 1 : 0) + (d.blobfinder ? 1 : 0) + (d.gripper ? 1 : 0) + d.fiducials.size();
    for (const RangerDef& x : d.rangers) n += x.beams.size();
    for (const BumperDef& x : d.bumpers) n += x.segments.size();
    return n;
}

DeviceDefs read_devices(const Reader& r, const YAML::Node& list, const std::string& path) {
    DeviceDefs out;
    if (!list.IsDefined()) return out;
    if (!list.IsSequence()) r.fail(list, path, "must be a list of devices, each {type: ..., pose: [x_m, y_m, yaw_deg], ...}");
    if (list.size() > 256) r.fail(list, path, "a model has at most 256 devices");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string p = path + "[" + std::to_string(i) + "]";
        const YAML::Node n = list[i];
        if (!n.IsMap()) r.fail(n, p, "must be a mapping {type: ..., ...}");
        const std::string type = r.get<std::string>(n, p, "type", "");
        const DeviceSection* s = find_device_section(type);
        if (s == nullptr) {
            std::string names;
            for (const DeviceSection& k : kSections) names += (names.empty() ? "" : ", ") + std::string(k.type);
            r.fail(n, p + ".type", (type.empty() ? std::string("missing") : "unknown device '" + type + "'") + " (expected one of: " + names + ")");
        }
        std::vector<std::string> allowed = s->keys();
        allowed.emplace_back("type");
        allowed.emplace_back("pose");
        r.only_keys(n, p, allowed);
        s->read(r, n, p, out);
        if (cone_count(out) > kMaxConesPerModel)
            r.fail(n, p, "a model's devices may have at most " + std::to_string(kMaxConesPerModel) +
                             " beams, segments and devices together (" + std::to_string(cone_count(out)) + " by here)");
    }
    return out;
}

}  // namespace troupe
