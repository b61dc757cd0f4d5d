#include "log_index.hpp"

#include "receive.hpp"

#include <troupe_lcm/world_snapshot_t.hpp>

#include <algorithm>
#include <stdexcept>

namespace troupe::view {

LogIndex::LogIndex(const std::string& path, const std::string& channel_prefix)
    : prefix_(channel_prefix), log_(path, "r") {
    if (!log_.good()) throw std::runtime_error(path + ": cannot read the log");
    const std::string world = prefix_ + "/WORLD", geometry = prefix_ + "/GEOMETRY";
    FILE* f = log_.getFilePtr();
    while (true) {
        const long long offset = ftello(f);
        const lcm::LogEvent* e = log_.readNextEvent();
        if (e == nullptr) break;
        if (e->channel == geometry && geometry_.empty()) {
            troupe_lcm::world_geometry_t g{};
            if (decode_message(e->data, static_cast<std::size_t>(e->datalen), g) && (trial_id_ == 0 || g.header.trial_id == trial_id_)) {
                trial_id_ = g.header.trial_id;
                geometry_.assign(static_cast<const std::uint8_t*>(e->data), static_cast<const std::uint8_t*>(e->data) + e->datalen);
            }
        } else if (e->channel == world) {
            troupe_lcm::world_snapshot_t s{};
            if (!decode_message(e->data, static_cast<std::size_t>(e->datalen), s)) continue;
            if (trial_id_ == 0) trial_id_ = s.header.trial_id;
            if (s.header.trial_id != trial_id_) continue;
            if (!snapshots_.empty() && s.header.step <= snapshots_.back().step) continue;  // out of order or repeated
            snapshots_.push_back({s.header.step, s.sim_time_s, s.util_final, offset});
        }
    }
    if (snapshots_.empty()) throw std::runtime_error(path + ": no " + world + " snapshot in the log (was the trial recorded with snapshots on?)");
    if (geometry_.empty()) throw std::runtime_error(path + ": no " + geometry + " in the log");
}

std::size_t LogIndex::at_or_before(std::int64_t step) const {
    const auto it = std::upper_bound(snapshots_.begin(), snapshots_.end(), step,
                                     [](std::int64_t s, const Snapshot& x) { return s < x.step; });
    return it == snapshots_.begin() ? 0 : static_cast<std::size_t>(it - snapshots_.begin() - 1);
}

std::size_t LogIndex::at_time(double t) const {
    const auto it = std::lower_bound(snapshots_.begin(), snapshots_.end(), t,
                                     [](const Snapshot& x, double s) { return x.sim_time_s < s; });
    if (it == snapshots_.end()) return snapshots_.size() - 1;
    if (it != snapshots_.begin() && t - (it - 1)->sim_time_s < it->sim_time_s - t) return static_cast<std::size_t>(it - snapshots_.begin() - 1);
    return static_cast<std::size_t>(it - snapshots_.begin());
}

std::vector<std::array<double, 2>> LogIndex::util_history() const {
    std::vector<std::array<double, 2>> out;
    out.reserve(snapshots_.size());
    for (const Snapshot& s : snapshots_) out.push_back({s.sim_time_s, s.util_final});
    return out;
}

void LogIndex::load(std::size_t i, Scene& scene) {
    scene.clear();
    scene.take(prefix_ + "/GEOMETRY", geometry_.data(), geometry_.size(), 0.0);
    fseeko(log_.getFilePtr(), snapshots_.at(i).offset, SEEK_SET);
    const lcm::LogEvent* e = log_.readNextEvent();  // the snapshot itself
    if (e != nullptr) scene.take(e->channel, e->data, static_cast<std::size_t>(e->datalen), 0.0);
    feed_until_next_snapshot(scene);
}

void LogIndex::feed_until_next_snapshot(Scene& scene) {
    const std::string world = prefix_ + "/WORLD", geometry = prefix_ + "/GEOMETRY";
    while (const lcm::LogEvent* e = log_.readNextEvent()) {
        if (e->channel == world) break;
        if (e->channel == geometry) continue;  // already known
        scene.take(e->channel, e->data, static_cast<std::size_t>(e->datalen), 0.0);
    }
}

}  // namespace troupe::view
