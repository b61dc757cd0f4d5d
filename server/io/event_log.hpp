// Writing a recording: an LCM event log (the format of lcm-logger, read by
// lcm-logplayer, troupe-view --replay and troupe-view render), or, for a path
// ending in .tlog, the same events in the compact format (common/compact_log.hpp,
// about a tenth the size; troupe-view replays it and exports it back to an LCM
// log). troupe-server --record writes every message it sends and every one it
// receives through it, so a recording lacks nothing the trial used, however
// busy the machine; an in-process trial is recorded the same way
// (tools/inprocess/trial_recorder).
#pragma once

#include "compact_log.hpp"

#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/robot_data_t.hpp>
#include <troupe_lcm/world_snapshot_t.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace troupe {

// Whether a recording at path is written in the compact format (its name ends in .tlog).
bool compact_recording_path(const std::string& path);
// Whether it is a re-simulation recording, the trial's inputs alone (its name ends in .trec).
bool resim_recording_path(const std::string& path);

// Where a recording's events go: a file (EventLogWriter), or memory (a
// re-simulation's events, tools/inprocess/resim_playback.hpp).
class EventSink {
public:
    virtual ~EventSink() = default;
    virtual void write_raw(const std::string& channel, const void* data, std::size_t size, std::int64_t timestamp_us,
                           const compact_log::EventHint& hint = {}) = 0;
    // false while nothing written would be kept (a re-simulation on its way to a step): a writer
    // that asks need not encode anything.
    virtual bool wanted() const { return true; }

    template <class Msg>
    void write(const std::string& channel, const Msg& msg, std::int64_t timestamp_us) {
        buffer_.resize(static_cast<std::size_t>(msg.getEncodedSize()));
        msg.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
        compact_log::EventHint hint;
        if constexpr (std::is_same_v<Msg, troupe_lcm::world_snapshot_t>) {
            hint.snapshot = true;
            hint.step = msg.header.step;
            hint.sim_time_s = msg.sim_time_s;
            hint.util_final = msg.util_final;
        } else if constexpr (std::is_same_v<Msg, troupe_lcm::robot_data_t>) {
            // The scan's ranges follow the fingerprint, header, sim_time_s, position2d and the scan's five fixed fields.
            hint.laser_offset = 8 + (msg.header.getEncodedSize() - 8) + 8 + (msg.position2d.getEncodedSize() - 8) + 20;
            hint.laser_count = msg.laser.count;
        }
        write_raw(channel, buffer_.data(), buffer_.size(), timestamp_us, hint);
    }

private:
    std::vector<std::uint8_t> buffer_;
};

class EventLogWriter final : public EventSink {
public:
    // Throws std::runtime_error naming the path when it cannot be written.
    explicit EventLogWriter(const std::string& path);

    void write_raw(const std::string& channel, const void* data, std::size_t size, std::int64_t timestamp_us,
                   const compact_log::EventHint& hint = {}) override;

    // Microseconds since the Unix epoch, as lcm-logger stamps events.
    static std::int64_t now_us();

private:
    std::unique_ptr<lcm::LogFile> log_;               // an LCM log, or
    std::unique_ptr<compact_log::Writer> compact_;    // the compact format
};

}  // namespace troupe
