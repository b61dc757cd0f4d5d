#include "scene.hpp"

#include "palette.hpp"
#include "receive.hpp"

#include <troupe_lcm/robot_data_t.hpp>
#include <troupe_lcm/robot_state_t.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace troupe::view {

namespace {

using nlohmann::json;

// Millimetres are plenty on screen, and keep a frame of 256 robots small.
double mm(double v) { return std::round(v * 1000.0) / 1000.0; }

template <class T>
json rounded(const std::vector<T>& v) {
    json out = json::array();
    for (const T& x : v) out.push_back(mm(static_cast<double>(x)));
    return out;
}

const char* state_name(std::int8_t s) {
    using T = troupe_lcm::trial_status_t;
    switch (s) {
        case T::WAITING: return "waiting";
        case T::RUNNING: return "running";
        case T::PAUSED: return "paused";
        case T::FINISHED: return "finished";
        default: return "unknown";
    }
}

std::string css(std::int32_t rgb) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "#%06x", static_cast<unsigned>(rgb) & 0xFFFFFFu);
    return buf;
}

json palette_json() {
    json behaviours = json::object();
    for (const auto& [name, rgb] : kBehaviourRgb) behaviours[std::string(name)] = css(rgb);
    return {{"home", css(kHomeRgb)}, {"wall", css(kWallRgb)}, {"trail", css(kTrailRgb)}, {"robot", css(kRobotRgb)},
            {"detached", css(kDetachedRobotRgb)}, {"behaviours", behaviours}, {"other", css(kOtherBehaviourRgb)},
            {"beacon", css(kBeaconRgb)}, {"obstacle", css(kObstacleRgb)}, {"object", css(kObjectRgb)}};
}

const char* paddles_name(std::int8_t p) { return p == 1 ? "open" : p == 2 ? "closed" : "moving"; }
const char* lift_name(std::int8_t l) { return l == 1 ? "down" : l == 2 ? "up" : "moving"; }

}  // namespace

bool Scene::take(const std::string& channel, const void* data, std::size_t size, double wall_time_s) {
    if (channel == geometry_channel_) {
        troupe_lcm::world_geometry_t g{};
        if (!decode_message(data, size, g)) return false;
        if (geometry_ && geometry_->header.trial_id != g.header.trial_id) clear();
        geometry_ = std::move(g);
        forget_robots_not_in_geometry();
        return true;
    }
    if (channel == world_channel_) {
        // Only the header now. On LCM's wire a message is its 8-byte type fingerprint, then its
        // fields in order, big-endian, a nested struct without a fingerprint of its own: the
        // header's trial_id and step are the int64s at bytes 8 and 16.
        struct { std::int64_t trial_id = 0, step = 0; } h;
        std::int64_t fingerprint = 0;
        if (size < 24 || __int64_t_decode_array(data, 0, 8, &fingerprint, 1) < 0 ||
            fingerprint != troupe_lcm::world_snapshot_t::getHash() ||
            __int64_t_decode_array(data, 8, 8, &h.trial_id, 1) < 0 || __int64_t_decode_array(data, 16, 8, &h.step, 1) < 0 ||
            h.step < 0)  // no trial has a step before 0
            return false;
        if (has_snapshot() && h.trial_id != trial_id()) {
            const auto g = geometry_;
            clear();
            if (g && g->header.trial_id == h.trial_id) {
                geometry_ = g;
                forget_robots_not_in_geometry();
            }
        }
        if (rate_wall_s_ < 0 || wall_time_s - rate_wall_s_ >= 1.0 || h.step < rate_step_) {
            if (rate_wall_s_ >= 0 && wall_time_s > rate_wall_s_ && h.step >= rate_step_)
                steps_per_s_ = (static_cast<double>(h.step) - static_cast<double>(rate_step_)) / (wall_time_s - rate_wall_s_);
            rate_wall_s_ = wall_time_s;
            rate_step_ = h.step;
        }
        snapshot_raw_.assign(static_cast<const std::uint8_t*>(data), static_cast<const std::uint8_t*>(data) + size);
        raw_trial_id_ = h.trial_id;
        raw_step_ = h.step;
        return true;
    }
    if (channel == status_channel_) {
        troupe_lcm::trial_status_t s{};
        if (!decode_message(data, size, s)) return false;
        status_ = std::move(s);
        return true;
    }
    if (const auto robot = channels_.robot_of_data(channel)) {
        return keep(data_, *robot, data, size);
    }
    if (const auto robot = channels_.robot_of_state(channel)) {
        return keep(states_, *robot, data, size);
    }
    return false;
}

const std::optional<troupe_lcm::world_snapshot_t>& Scene::snapshot() const {
    decode_snapshot();
    return snapshot_;
}

void Scene::decode_snapshot() const {
    if (snapshot_raw_.empty()) return;
    troupe_lcm::world_snapshot_t s{};
    if (decode_message(snapshot_raw_.data(), snapshot_raw_.size(), s)) {
        if (!history_fixed_ && (util_history_.empty() || util_history_.back()[0] < s.sim_time_s))
            util_history_.push_back({s.sim_time_s, s.util_final});
        snapshot_ = std::move(s);
    }
    snapshot_raw_.clear();
}

bool Scene::keep(std::map<std::string, std::vector<std::uint8_t>>& latest, const std::string& robot, const void* data,
                 std::size_t size) {
    auto it = latest.find(robot);
    if (it == latest.end()) {
        const bool known = geometry_ ? robot_names_.count(robot) > 0 : latest.size() < kMaxRobotsBeforeGeometry;
        if (!known) {
            ++ignored_robot_messages_;
            return false;
        }
        it = latest.emplace(robot, std::vector<std::uint8_t>{}).first;
    }
    it->second.assign(static_cast<const std::uint8_t*>(data), static_cast<const std::uint8_t*>(data) + size);
    return true;
}

void Scene::forget_robots_not_in_geometry() {
    robot_names_.clear();
    for (int i = 0; i < geometry_->robots_count && i < static_cast<int>(geometry_->robot_names.size()); ++i)
        robot_names_.insert(geometry_->robot_names[static_cast<std::size_t>(i)]);
    for (auto* latest : {&data_, &states_})
        for (auto it = latest->begin(); it != latest->end();)
            it = robot_names_.count(it->first) > 0 ? std::next(it) : latest->erase(it);
}

void Scene::clear() {
    geometry_.reset();
    robot_names_.clear();
    snapshot_.reset();
    snapshot_raw_.clear();
    raw_step_ = -1;
    status_.reset();
    data_.clear();
    states_.clear();
    if (!history_fixed_) util_history_.clear();
    rate_wall_s_ = -1.0;
    steps_per_s_ = 0.0;
}

std::int64_t Scene::trial_id() const {
    if (status_) return status_->header.trial_id;
    if (!snapshot_raw_.empty()) return raw_trial_id_;
    if (snapshot_) return snapshot_->header.trial_id;
    return geometry_ ? geometry_->header.trial_id : 0;
}

std::int64_t Scene::step() const {
    if (!snapshot_raw_.empty()) return raw_step_;
    return snapshot_ ? snapshot_->header.step : status_ ? status_->header.step : 0;
}

namespace {
// The robot models and what each device covers: the page draws them by type (viewer.js, DEVICE_STYLES).
json models_json(const troupe_lcm::world_geometry_t& g) {
    json models = json::array();
    for (const auto& m : g.models) {
        json devices = json::array();
        for (const auto& d : m.devices) {
            json cones = json::array();
            for (int c = 0; c < d.cones_count; ++c)
                cones.push_back({d.cone_x_m[c], d.cone_y_m[c], d.cone_yaw_rad[c], d.cone_fov_rad[c], d.cone_min_range_m[c], d.cone_max_range_m[c]});
            devices.push_back({{"type", d.type}, {"index", d.index}, {"cones", cones}});
        }
        models.push_back({{"name", m.name}, {"radius_m", m.radius_m}, {"devices", devices}});
    }
    return models;
}
// The beacons as [id, x_m, y_m] (a geometry of a world without beacons has none).
json beacons_json(const troupe_lcm::world_geometry_t& g) {
    json out = json::array();
    const std::size_t n = std::min({g.beacon_ids.size(), g.beacon_x_m.size(), g.beacon_y_m.size()});
    for (std::size_t i = 0; i < n; ++i) out.push_back({g.beacon_ids[i], g.beacon_x_m[i], g.beacon_y_m[i]});
    return out;
}
// Each robot's index into models; a geometry without models (an older log) has every robot of model 0.
json robot_models_json(const troupe_lcm::world_geometry_t& g) {
    if (g.models_count == 0) return json::array();
    json out = json::array();
    for (int i = 0; i < g.robots_count; ++i) {
        const int m = static_cast<std::size_t>(i) < g.robot_models.size() ? g.robot_models[static_cast<std::size_t>(i)] : 0;
        out.push_back(m >= 0 && m < g.models_count ? m : 0);
    }
    return out;
}

// The floor plan's wall rectangles, [x_min, y_min, x_max, y_max] each (a short array is read as far as all four go).
json floor_plan_json(const troupe_lcm::world_geometry_t& g) {
    json out = json::array();
    const std::size_t n = std::min({g.floor_plan_x_min_m.size(), g.floor_plan_y_min_m.size(), g.floor_plan_x_max_m.size(),
                                    g.floor_plan_y_max_m.size()});
    for (std::size_t i = 0; i < n; ++i)
        out.push_back({g.floor_plan_x_min_m[i], g.floor_plan_y_min_m[i], g.floor_plan_x_max_m[i], g.floor_plan_y_max_m[i]});
    return out;
}

// Obstacles, object kinds, each object's kind and the extra homes (world_geometry_t's last block):
// {polygons: [[[x, y], ...], ...], circles: [[x, y, r], ...], homes: [[x0, x1, y0, y1], ...],
//  object_kinds: [{name, shape: "box"|"disc", length_m, width_m, color}], objects: [kind, ...]}.
json obstacles_json(const troupe_lcm::world_geometry_t& g) {
    json polygons = json::array(), circles = json::array(), homes = json::array(), kinds = json::array();
    std::size_t v = 0;
    for (const std::int32_t count : g.polygon_vertex_counts) {
        json poly = json::array();
        for (std::int32_t k = 0; k < count && v < g.polygon_x_m.size() && v < g.polygon_y_m.size(); ++k, ++v)
            poly.push_back({g.polygon_x_m[v], g.polygon_y_m[v]});
        polygons.push_back(poly);
    }
    const std::size_t nc = std::min({g.circle_x_m.size(), g.circle_y_m.size(), g.circle_radius_m.size()});
    for (std::size_t i = 0; i < nc; ++i) circles.push_back({g.circle_x_m[i], g.circle_y_m[i], g.circle_radius_m[i]});
    const std::size_t nh = std::min({g.homes_x_min_m.size(), g.homes_x_max_m.size(), g.homes_y_min_m.size(), g.homes_y_max_m.size()});
    for (std::size_t i = 0; i < nh; ++i) homes.push_back({g.homes_x_min_m[i], g.homes_x_max_m[i], g.homes_y_min_m[i], g.homes_y_max_m[i]});
    const std::size_t nk = std::min({g.object_kind_names.size(), g.object_kind_shapes.size(), g.object_kind_length_m.size(),
                                     g.object_kind_width_m.size(), g.object_kind_colors.size()});
    for (std::size_t i = 0; i < nk; ++i)
        kinds.push_back({{"name", g.object_kind_names[i]},
                         {"shape", g.object_kind_shapes[i] == troupe_lcm::world_geometry_t::OBJECT_DISC ? "disc" : "box"},
                         {"length_m", g.object_kind_length_m[i]}, {"width_m", g.object_kind_width_m[i]},
                         {"color", g.object_kind_colors[i]}});
    json objects = json::array();
    for (const std::int32_t k : g.object_kinds) objects.push_back(k >= 0 && static_cast<std::size_t>(k) < nk ? k : 0);
    return {{"polygons", polygons}, {"circles", circles}, {"homes", homes}, {"object_kinds", kinds}, {"objects", objects}};
}
}  // namespace

json Scene::geometry_json() const {
    if (!geometry_) return {{"type", "geometry"}, {"known", false}};
    const auto& g = *geometry_;
    json walls = json::array();
    for (int i = 0; i < g.walls_count; ++i) walls.push_back({g.wall_x0_m[i], g.wall_y0_m[i], g.wall_x1_m[i], g.wall_y1_m[i]});
    return {{"type", "geometry"}, {"known", true}, {"trial_id", std::to_string(g.header.trial_id)},
            {"world", g.world}, {"time_step_s", g.time_step_s}, {"time_limit_s", g.time_limit_s},
            {"arena", {g.arena_width_m, g.arena_height_m}}, {"walls", walls},
            {"home", {g.home_x_min_m, g.home_x_max_m, g.home_y_min_m, g.home_y_max_m}},
            {"robot_radius_m", g.robot_radius_m}, {"puck_radius_m", g.puck_radius_m},
            {"laser", {{"samples", g.laser_samples}, {"fov_rad", g.laser_fov_rad}, {"max_range_m", g.laser_max_range_m},
                       {"offset_m", g.laser_offset_m}}},
            {"camera", {{"fov_rad", g.camera_fov_rad}, {"max_range_m", g.camera_max_range_m}}},
            {"gripper", {{"reach_m", g.gripper_reach_m}, {"width_m", g.gripper_width_m}}},
            {"robots", g.robot_names}, {"puck_colors", g.puck_colors}, {"palette", palette_json()},
            {"models", models_json(g)}, {"robot_models", robot_models_json(g)},
            {"beacons", beacons_json(g)}, {"floor_plan", floor_plan_json(g)}, {"obstacles", obstacles_json(g)}};
}

json Scene::util_json() const {
    decode_snapshot();
    json t = json::array(), u = json::array();
    // At most about 2000 points: a chart is not wider than that.
    const std::size_t every = std::max<std::size_t>(1, util_history_.size() / 2000);
    for (std::size_t i = 0; i < util_history_.size(); i += every) {
        t.push_back(mm(util_history_[i][0]));
        u.push_back(mm(util_history_[i][1]));
    }
    if (!util_history_.empty() && (util_history_.size() - 1) % every != 0) {
        t.push_back(mm(util_history_.back()[0]));
        u.push_back(mm(util_history_.back()[1]));
    }
    return {{"type", "util"}, {"t", t}, {"util", u}};
}

json Scene::frame_json(const FrameOptions& options, bool replay) const {
    json f = {{"type", "frame"}, {"replay", replay}, {"steps_per_s", std::round(steps_per_s_)}};
    if (status_) {
        f["state"] = state_name(status_->state);
        f["end_reason"] = status_->end_reason;
        f["total"] = {status_->total[0], status_->total[1], status_->total[2]};
        f["attached"] = status_->robots_attached;
        f["status_step"] = status_->header.step;
    }
    decode_snapshot();
    if (!snapshot_) return f;
    const auto& s = *snapshot_;
    f["step"] = s.header.step;
    f["t"] = mm(s.sim_time_s);
    f["util"] = mm(s.util_final);
    f["home"] = {s.home[0], s.home[1], s.home[2]};
    f["state_hash"] = std::to_string(static_cast<std::uint64_t>(s.state_hash));
    if (geometry_) f["realtime_factor"] = std::round(steps_per_s_ * geometry_->time_step_s * 10) / 10;
    f["robots"] = {{"x", rounded(s.robot_x_m)}, {"y", rounded(s.robot_y_m)}, {"yaw", rounded(s.robot_yaw_rad)},
                   {"status", s.robot_status}, {"behaviour", s.robot_behaviour}, {"carrying", s.robot_carrying}};
    f["behaviours"] = s.behaviour_names;
    f["pucks"] = {{"x", rounded(s.puck_x_m)}, {"y", rounded(s.puck_y_m)}, {"status", s.puck_status}};
    if (s.objects_count > 0) f["objects"] = {{"x", rounded(s.object_x_m)}, {"y", rounded(s.object_y_m)}, {"yaw", rounded(s.object_yaw_rad)}};
    if (options.lasers && geometry_) {
        // Every 5th beam of each robot's latest scan: enough to see what it sees.
        json lasers = json::array();
        for (const std::string& name : geometry_->robot_names) {
            const auto it = data_.find(name);
            troupe_lcm::robot_data_t d{};
            if (it == data_.end() || !decode_message(it->second.data(), it->second.size(), d)) { lasers.push_back(nullptr); continue; }
            json r = json::array();
            for (std::size_t i = 0; i < d.laser.ranges_m.size(); i += 5) r.push_back(mm(d.laser.ranges_m[i]));
            lasers.push_back(r);
        }
        f["lasers"] = lasers;
        f["laser_every"] = 5;
    }
    if (options.selected >= 0) f["selected"] = selected_json(options.selected);
    return f;
}

json Scene::selected_json(int robot) const {
    if (!geometry_ || robot >= geometry_->robots_count) return nullptr;
    const std::string& name = geometry_->robot_names[static_cast<std::size_t>(robot)];
    json out = {{"index", robot}, {"name", name}};
    if (const auto it = states_.find(name); it != states_.end()) {
        troupe_lcm::robot_state_t st{};
        if (decode_message(it->second.data(), it->second.size(), st)) {
            // The algorithm's named values in its own order, as [name, value] pairs: the page shows each by name.
            json values = json::array();
            for (std::size_t i = 0; i < st.value_names.size() && i < st.values.size(); ++i)
                values.push_back({st.value_names[i], st.values[i]});
            out["state"] = {{"step", st.header.step}, {"algorithm", st.algorithm}, {"behaviour", st.behaviour},
                            {"network_row", st.network_row},
                            {"conditions", {{"obstacle", st.obstacle}, {"puck", st.puck}, {"grasping", st.grasping},
                                            {"break_beam", st.break_beam}, {"inside_home", st.inside_home}}},
                            {"puck_color", st.puck_color}, {"carried_color", st.carried_color}, {"values", values}};
        }
    }
    if (const auto it = data_.find(name); it != data_.end()) {
        troupe_lcm::robot_data_t d{};
        if (decode_message(it->second.data(), it->second.size(), d)) {
            float nearest = d.laser.max_range_m;
            int at = -1;
            for (std::size_t i = 0; i < d.laser.ranges_m.size(); ++i)
                if (d.laser.ranges_m[i] < nearest) { nearest = d.laser.ranges_m[i]; at = static_cast<int>(i); }
            json blobs = json::array();
            for (const auto& b : d.blobfinder.blobs)
                blobs.push_back({{"color", b.color}, {"range_m", mm(b.range_m)}, {"bearing_rad", mm(b.bearing_rad)}, {"area", b.area}});
            json fiducials = json::array();  // per finder, its items
            for (const auto& f : d.fiducials) {
                json items = json::array();
                for (const auto& item : f.items)
                    items.push_back({{"id", item.id}, {"robot", item.kind == troupe_lcm::fiducial_item_t::KIND_ROBOT},
                                     {"range_m", mm(item.range_m)}, {"bearing_rad", mm(item.bearing_rad)}});
                fiducials.push_back(items);
            }
            out["readings"] = {
                {"step", d.header.step},
                {"gps", {mm(d.gps.x_m), mm(d.gps.y_m), mm(d.gps.heading_rad)}},
                {"odometry", {mm(d.position2d.px_m), mm(d.position2d.py_m), mm(d.position2d.pa_rad)}},
                {"speed_mps", mm(d.position2d.vx_mps)}, {"turn_radps", mm(d.position2d.va_radps)}, {"stall", d.position2d.stall},
                {"laser_nearest_m", mm(nearest)},
                {"laser_nearest_bearing_rad", at < 0 ? json(nullptr) : json(mm(d.laser.min_angle_rad + d.laser.resolution_rad * static_cast<float>(at)))},
                {"laser", rounded(d.laser.ranges_m)}, {"laser_min_angle_rad", d.laser.min_angle_rad},
                {"laser_resolution_rad", d.laser.resolution_rad},
                {"blobs", blobs},
                {"fiducials", fiducials},
                {"gripper", {{"paddles", paddles_name(d.gripper.paddles)}, {"lift", lift_name(d.gripper.lift)},
                             {"break_beam", (d.gripper.beams & 1) != 0}, {"stored", d.gripper.stored}}}};
        }
    }
    return out;
}

}  // namespace troupe::view
