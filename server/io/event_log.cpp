#include "event_log.hpp"

#include <chrono>
#include <stdexcept>

namespace troupe {

bool compact_recording_path(const std::string& path) {
    return path.size() > 5 && path.compare(path.size() - 5, 5, ".tlog") == 0;
}

bool resim_recording_path(const std::string& path) {
    return path.size() > 5 && path.compare(path.size() - 5, 5, ".trec") == 0;
}

EventLogWriter::EventLogWriter(const std::string& path) {
    if (compact_recording_path(path)) {
        compact_ = std::make_unique<compact_log::Writer>(path);
        return;
    }
    log_ = std::make_unique<lcm::LogFile>(path, "w");
    if (!log_->good()) throw std::runtime_error(path + ": cannot write the log");
}

void EventLogWriter::write_raw(const std::string& channel, const void* data, std::size_t size, std::int64_t timestamp_us,
                               const compact_log::EventHint& hint) {
    if (compact_) {
        compact_->write(channel, data, size, timestamp_us, hint);
        return;
    }
    lcm::LogEvent e;
    e.eventnum = 0;  // LogFile numbers the events itself
    e.timestamp = timestamp_us;
    e.channel = channel;
    e.datalen = static_cast<std::int32_t>(size);
    e.data = const_cast<void*>(data);
    log_->writeEvent(&e);
}

std::int64_t EventLogWriter::now_us() {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace troupe
