#include "log_index.hpp"

#include "input_file.hpp"
#include "receive.hpp"

#include <troupe_lcm/world_snapshot_t.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace troupe::view {

namespace {

constexpr std::uint8_t kEventSync[4] = {0xED, 0xA1, 0xDA, 0x01};  // every event of an LCM log begins so

// path, once it is known to be a regular file of a sane size (LCM's reader would block on a FIFO
// and read a device for ever).
const std::string& checked(const std::string& path) {
    check_input_file(path, kMaxLogFileBytes, "the log");
    return path;
}

}  // namespace

LogIndex::LogIndex(const std::string& path, const std::string& channel_prefix, const std::atomic<bool>* stop,
                   const resim::Resimulator& resimulator)
    : channels_(channel_prefix), log_(checked(path), "r") {
    if (!log_.good()) throw std::runtime_error(path + ": cannot read the log");
    FILE* f = log_.getFilePtr();
    if (compact_log::is_compact(f)) {
        index_compact(path, stop);
        if (inputs_) open_resim(path, resimulator);
        return;
    }
    // LCM's reader skips what is not an event, byte by byte, to the end: a file that does not begin
    // with one is not a log, and is refused before that.
    std::uint8_t head[4] = {};
    if (std::fread(head, 1, sizeof head, f) != sizeof head || std::memcmp(head, kEventSync, sizeof head) != 0)
        throw std::runtime_error(path + ": not an LCM log (it does not begin with an event) nor a compact recording");
    fseeko(f, 0, SEEK_SET);
    const std::string world = channels_.world(), geometry = channels_.geometry();
    while (true) {
        if (stop != nullptr && *stop) throw LogInterrupted(path + ": indexing stopped by a signal");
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

LogIndex::~LogIndex() = default;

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

void LogIndex::index_compact(const std::string& path, const std::atomic<bool>* stop) {
    compact_ = std::make_unique<compact_log::Reader>(log_.getFilePtr(), path);
    compact_log::BlockHead head;
    while (compact_->next_head(head)) {
        if (stop != nullptr && *stop) throw LogInterrupted(path + ": indexing stopped by a signal");
        const long long b = static_cast<long long>(blocks_.size());
        blocks_.push_back(head.offset);
        for (const compact_log::SnapshotEntry& s : head.snapshots) {
            if (!snapshots_.empty() && s.step <= snapshots_.back().step) continue;  // out of order or repeated
            snapshots_.push_back({s.step, s.sim_time_s, s.util_final, b, s.event});
        }
    }
    const std::string world = channels_.world(), geometry = channels_.geometry();
    // A re-simulation recording begins with its header; its GEOMETRY is made again (open_resim).
    if (!blocks_.empty() && !block(0).empty() && block(0).front().channel == channels_.resim_header()) {
        if (snapshots_.empty()) throw std::runtime_error(path + ": no step in the re-simulation recording");
        inputs_ = std::make_unique<Inputs>(*this);
        const std::string end = channels_.resim_end();
        for (const compact_log::Event& e : block(blocks_.size() - 1))
            if (e.channel == end) {
                inputs_->has_end_ = true;
                inputs_->end_ = e.data;
            }
        return;
    }
    for (std::size_t b = 0; b < blocks_.size() && geometry_.empty(); ++b) take_geometry(block(b));
    if (snapshots_.empty()) throw std::runtime_error(path + ": no " + world + " snapshot in the recording");
    if (geometry_.empty()) throw std::runtime_error(path + ": no " + geometry + " in the recording");
}

void LogIndex::open_resim(const std::string& path, const resim::Resimulator& resimulator) {
    if (!resimulator)
        throw std::runtime_error(path + ": a re-simulation recording (--record-format resim), which troupe-view plays; this reader cannot");
    const std::vector<std::uint8_t> header = block(0).front().data;
    resim_ = resimulator(header, *inputs_, path);
    take_geometry(resim_->events_at(first_step()));
    if (geometry_.empty()) throw std::runtime_error(path + ": its re-simulation has no " + channels_.geometry());
}

void LogIndex::take_geometry(const std::vector<compact_log::Event>& events) {
    const std::string geometry = channels_.geometry();
    for (const compact_log::Event& e : events)
        if (e.channel == geometry) {
            troupe_lcm::world_geometry_t g{};
            if (!decode_message(e.data.data(), e.data.size(), g)) continue;
            trial_id_ = g.header.trial_id;
            geometry_ = e.data;
            return;
        }
}

const std::vector<std::uint8_t>* LogIndex::Inputs::at_step(std::int64_t step) {
    const std::vector<Snapshot>& s = log_.snapshots_;
    const auto it = std::lower_bound(s.begin(), s.end(), step, [](const Snapshot& x, std::int64_t k) { return x.step < k; });
    if (it == s.end() || it->step != step) return nullptr;
    const std::vector<compact_log::Event>& events = log_.block(static_cast<std::size_t>(it->offset));
    return it->event < events.size() ? &events[it->event].data : nullptr;
}

const std::vector<compact_log::Event>& LogIndex::block(std::size_t b) {
    if (b != cached_block_) {
        cached_block_ = static_cast<std::size_t>(-1);
        compact_->read_block(blocks_.at(b), cached_events_);
        cached_block_ = b;
    }
    return cached_events_;
}

void LogIndex::export_lcmlog(const std::string& out) {
    lcm::LogFile to(out, "w");
    if (!to.good()) throw std::runtime_error(out + ": cannot write the log");
    auto put = [&](const std::string& channel, const void* data, std::size_t size, std::int64_t timestamp_us) {
        lcm::LogEvent e;
        e.eventnum = 0;
        e.timestamp = timestamp_us;
        e.channel = channel;
        e.datalen = static_cast<std::int32_t>(size);
        e.data = const_cast<void*>(data);
        to.writeEvent(&e);
    };
    if (resim_) {
        resim_->replay_all([&](const compact_log::Event& e) { put(e.channel, e.data.data(), e.data.size(), e.timestamp_us); });
    } else if (compact_) {
        for (std::size_t b = 0; b < blocks_.size(); ++b)
            for (const compact_log::Event& e : block(b)) put(e.channel, e.data.data(), e.data.size(), e.timestamp_us);
    } else {
        fseeko(log_.getFilePtr(), 0, SEEK_SET);
        while (const lcm::LogEvent* e = log_.readNextEvent()) put(e->channel, e->data, static_cast<std::size_t>(e->datalen), e->timestamp);
    }
    if (std::fflush(to.getFilePtr()) != 0) throw std::runtime_error(out + ": cannot write the log");
}

void LogIndex::load(std::size_t i, Scene& scene) {
    scene.clear();
    scene.take(channels_.geometry(), geometry_.data(), geometry_.size(), 0.0);
    if (resim_) {
        const std::string geometry = channels_.geometry();
        for (const compact_log::Event& e : resim_->events_at(snapshots_.at(i).step))
            if (e.channel != geometry) scene.take(e.channel, e.data.data(), e.data.size(), 0.0);
        return;
    }
    if (compact_) {
        const Snapshot& s = snapshots_.at(i);
        const std::vector<compact_log::Event>& events = block(static_cast<std::size_t>(s.offset));
        const std::string world = channels_.world(), geometry = channels_.geometry();
        for (std::size_t k = s.event; k < events.size(); ++k) {
            const compact_log::Event& e = events[k];
            if (k > s.event && e.channel == world) break;
            if (e.channel == geometry) continue;  // already known
            scene.take(e.channel, e.data.data(), e.data.size(), 0.0);
        }
        return;
    }
    fseeko(log_.getFilePtr(), snapshots_.at(i).offset, SEEK_SET);
    const lcm::LogEvent* e = log_.readNextEvent();  // the snapshot itself
    if (e != nullptr) scene.take(e->channel, e->data, static_cast<std::size_t>(e->datalen), 0.0);
    feed_until_next_snapshot(scene);
}

void LogIndex::feed_until_next_snapshot(Scene& scene) {
    const std::string world = channels_.world(), geometry = channels_.geometry();
    while (const lcm::LogEvent* e = log_.readNextEvent()) {
        if (e->channel == world) break;
        if (e->channel == geometry) continue;  // already known
        scene.take(e->channel, e->data, static_cast<std::size_t>(e->datalen), 0.0);
    }
}

}  // namespace troupe::view
