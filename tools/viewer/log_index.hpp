// A recording of one trial, indexed by step: an LCM event log
// (lcm-logger's format, as `troupe-run --record` writes it) or a compact one
// (common/compact_log.hpp, `--record-format compact`), told apart by their first
// bytes. The index holds where each world snapshot is in the
// file, its simulated time and Util, and the trial's geometry. Replay and
// render read a step's state through it without holding the log in memory.
// A compact recording is indexed from its blocks' snapshot tables alone. A
// re-simulation recording (common/resim_format.hpp) is a compact one whose
// snapshots are its steps' inputs: its events are made again by the
// Resimulator it is opened with (troupe-view's: tools/inprocess), since the
// viewer itself knows the wire types only.
// Only a regular file that begins with an LCM event or the compact format's mark is read: a device, a
// FIFO or a file of zeros is refused at once, and indexing stops when asked.
#pragma once

#include "channels.hpp"
#include "compact_log.hpp"
#include "resim_format.hpp"
#include "scene.hpp"

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace troupe::view {

// The largest log indexed: far above any trial's (38 MB for a 13-minute env1 trial), far below a disk's.
inline constexpr std::uintmax_t kMaxLogFileBytes = std::uintmax_t{64} << 30;

struct LogInterrupted : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class LogIndex {
public:
    struct Snapshot {
        std::int64_t step = 0;
        double sim_time_s = 0.0;
        double util_final = 0.0;
        long long offset = 0;  // where its event starts in the file (an LCM log) or its block's index (compact)
        std::uint32_t event = 0;  // compact: its index among its block's events
    };

    // Reads the whole log once (a compact one: its snapshot tables). Throws std::runtime_error when
    // it cannot be read, is not a regular file (InputFileError), is neither an LCM log nor a compact
    // one, is damaged (compact_log::FormatError, naming the block's offset), or holds no world snapshot of prefix
    // (of its first trial, when it holds several); LogInterrupted when stop is set meanwhile. A
    // re-simulation recording needs resimulator; resim::ReplayError when it cannot be replayed.
    LogIndex(const std::string& path, const std::string& channel_prefix, const std::atomic<bool>* stop = nullptr,
             const resim::Resimulator& resimulator = {});
    ~LogIndex();

    const std::vector<Snapshot>& snapshots() const { return snapshots_; }
    std::int64_t first_step() const { return snapshots_.front().step; }
    std::int64_t last_step() const { return snapshots_.back().step; }
    // The last snapshot at or before step (the first when step is earlier).
    std::size_t at_or_before(std::int64_t step) const;
    // The snapshot nearest to a simulated time.
    std::size_t at_time(double sim_time_s) const;

    // Puts the scene in the state of snapshot i: the geometry, that snapshot,
    // and everything logged after it up to the next one (the robots' readings
    // and states of that step, the latest status).
    void load(std::size_t i, Scene& scene);
    bool compact() const { return compact_ != nullptr; }
    bool resimulated() const { return resim_ != nullptr; }
    // Writes every event of the recording, in order, as an LCM event log at out (lcm-logplayer's input).
    void export_lcmlog(const std::string& out);
    // Util_Final against simulated time, one point per snapshot.
    std::vector<std::array<double, 2>> util_history() const;

private:
    void feed_until_next_snapshot(Scene& scene);
    void index_compact(const std::string& path, const std::atomic<bool>* stop);
    const std::vector<compact_log::Event>& block(std::size_t b);  // decoded, the last one kept
    void open_resim(const std::string& path, const resim::Resimulator& resimulator);
    // The first GEOMETRY among events that decodes, as the trial's (and its id); none: left as is.
    void take_geometry(const std::vector<compact_log::Event>& events);

    // A re-simulation recording's inputs, read from its blocks as the re-simulation asks.
    class Inputs final : public resim::RecordedInputs {
    public:
        explicit Inputs(LogIndex& log) : log_(log) {}
        const std::vector<std::uint8_t>* at_step(std::int64_t step) override;
        const std::vector<std::uint8_t>* at_end() override { return has_end_ ? &end_ : nullptr; }
        std::int64_t last_step() const override { return log_.last_step(); }
        bool has_end_ = false;
        std::vector<std::uint8_t> end_;

    private:
        LogIndex& log_;
    };
    std::unique_ptr<Inputs> inputs_;                 // a re-simulation recording's
    std::unique_ptr<resim::Resimulation> resim_;     // its re-simulation

    std::unique_ptr<compact_log::Reader> compact_;  // set for a compact recording
    std::vector<long long> blocks_;                  // compact: where each block starts
    std::size_t cached_block_ = static_cast<std::size_t>(-1);
    std::vector<compact_log::Event> cached_events_;

    Channels channels_;
    lcm::LogFile log_;
    std::int64_t trial_id_ = 0;
    std::vector<std::uint8_t> geometry_;  // the trial's first world_geometry_t, raw
    std::vector<Snapshot> snapshots_;
};

}  // namespace troupe::view
