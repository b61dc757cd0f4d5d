// The compact recording format: a trial's LCM events (the same channels,
// messages and order as an lcm-logger log) in zlib-compressed blocks. Each
// block begins at a world snapshot and holds up to kSnapshotsPerBlock of them;
// a small table of its snapshots (step, simulated time, Util_Final) is
// compressed apart from the events, so an index reads the tables and skips the
// events. Within a block a message is stored as runs of bytes unchanged from,
// and bytes new against, the last message of its channel (most bytes of a
// step repeat the step before), and a laser's
// ranges, flagged by the writer, are kept to the millimetre (the precision
// troupe-view shows) as second differences along the scan, with the beam the
// viewer calls nearest kept exactly. Every length is bounded and every block
// carries a CRC-32, so a damaged file is an error naming its offset, never a
// crash. Writer and reader are both here: the format has one definition.
#pragma once

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace troupe::compact_log {

// The first 8 bytes of a compact recording (a plain LCM log begins 0xEDA1DA01).
inline constexpr char kFileMagic[8] = {'T', 'R', 'P', 'L', 'O', 'G', 'Z', '1'};
inline constexpr int kSnapshotsPerBlock = 128;
// A block's events or table, uncompressed, are at most this long (a block is cut sooner).
inline constexpr std::uint32_t kMaxBlockBytes = 64u << 20;

struct FormatError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// What the writer knows of an event beyond its bytes.
struct EventHint {
    bool snapshot = false;  // a world snapshot: a block may begin here
    std::int64_t step = 0;  // of a snapshot
    double sim_time_s = 0.0;
    double util_final = 0.0;
    // A laser scan in the message: count big-endian floats at byte laser_offset, the
    // scan's max_range_m 8 bytes before its count (laser_data_t's layout). -1: none.
    int laser_offset = -1;
    int laser_count = 0;
};

class Writer {
public:
    // Throws std::runtime_error naming path when it cannot be written.
    explicit Writer(const std::string& path);
    ~Writer();
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    void write(const std::string& channel, const void* data, std::size_t size, std::int64_t timestamp_us, const EventHint& hint);
    // Writes the block under way (the destructor does too).
    void flush();

private:
    struct Impl;
    Impl* impl_;
};

struct Event {
    std::string channel;
    std::int64_t timestamp_us = 0;
    std::vector<std::uint8_t> data;
};

struct SnapshotEntry {
    std::int64_t step = 0;
    double sim_time_s = 0.0;
    double util_final = 0.0;
    std::uint32_t event = 0;  // its index among its block's events
};

struct BlockHead {
    long long offset = 0;  // where the block starts in the file
    std::vector<SnapshotEntry> snapshots;
};

// A block's events from its raw (decompressed) bytes; where names the block in errors (FormatError).
void decode_events(const std::uint8_t* data, std::size_t size, const std::string& where, std::vector<Event>& events);

// Whether f (at its start) holds a compact recording; leaves f at the start.
bool is_compact(std::FILE* f);

class Reader {
public:
    // f: an open file of the compact format; reading starts at its first block. Throws FormatError naming path.
    Reader(std::FILE* f, std::string path);
    // The next block's head from the current position (skipping its events); false at the
    // end or at a block cut short by the end of the file (a recording whose writer was killed).
    // Throws FormatError for a damaged block.
    bool next_head(BlockHead& head);
    // Every event of the block at offset.
    void read_block(long long offset, std::vector<Event>& events);

private:
    std::FILE* f_;
    std::string path_;
};

}  // namespace troupe::compact_log
