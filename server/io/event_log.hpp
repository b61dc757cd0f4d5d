// Writing an LCM event log (the format of lcm-logger, read by lcm-logplayer,
// troupe-view --replay and troupe-view render). troupe-server --record writes
// every message it sends and every one it receives through it, so a
// recording lacks nothing the trial used, however busy the machine; an
// in-process trial is recorded the same way (tools/inprocess/trial_recorder).
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace troupe {

class EventLogWriter {
public:
    // Throws std::runtime_error naming the path when it cannot be written.
    explicit EventLogWriter(const std::string& path);

    void write_raw(const std::string& channel, const void* data, std::size_t size, std::int64_t timestamp_us);
    template <class Msg>
    void write(const std::string& channel, const Msg& msg, std::int64_t timestamp_us) {
        buffer_.resize(static_cast<std::size_t>(msg.getEncodedSize()));
        msg.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
        write_raw(channel, buffer_.data(), buffer_.size(), timestamp_us);
    }

    // Microseconds since the Unix epoch, as lcm-logger stamps events.
    static std::int64_t now_us();

private:
    lcm::LogFile log_;
    std::vector<std::uint8_t> buffer_;
};

}  // namespace troupe
