#include "device_sections.hpp"

#include "number_keys.hpp"
#include "world_keys.hpp"
#include "world_loader.hpp"

#include <yaml-cpp/yaml.h>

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
    }
    return out;
}

}  // namespace troupe
