// The compact recording format (compact_log.hpp). A file is kFileMagic, then
// blocks; a block is a 28-byte head (magic, snapshot count, the table's and the
// events' compressed and raw lengths, CRC-32 of both compressed parts), the
// compressed table, the compressed events. All integers little-endian.
// A block's events, raw: the channel count and the lengths of its parts, then
// the parts: the event heads (flags, channel: an index into the block's own
// list, a new name spelt out on first use; timestamp as a zigzag delta; length;
// for a laser-coded event its scan's offset, count and nearest beam), the
// scans' residuals (one zigzag varint per beam), and each channel's message
// bodies one after another: the first of a block whole, each later one of the
// same length as runs (so many bytes unchanged, so many new, the new bytes).
// Like bytes kept together compress better; the runs leave zlib little to do.
#include "compact_log.hpp"
#include "varint.hpp"

#include <zlib.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <unordered_map>

namespace troupe::compact_log {

namespace {

constexpr std::uint32_t kBlockMagic = 0x4B4C4254;  // "TBLK"
constexpr std::size_t kHeadBytes = 28;
constexpr std::uint8_t kRuns = 1, kLaser = 2;
constexpr std::size_t kTableEntryBytes = 28;
constexpr std::size_t kMaxChannelBytes = 4096;
constexpr int kLevel = 6;  // zlib's

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
std::uint32_t get_u32(const std::uint8_t* p) {
    return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
}
std::uint64_t zigzag(std::int64_t v) { return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63); }
std::int64_t unzigzag(std::uint64_t v) { return static_cast<std::int64_t>(v >> 1) ^ -static_cast<std::int64_t>(v & 1); }
// a + b modulo 2^64: a crafted delta must not overflow a signed sum (the result is checked after).
std::int64_t wrapping_add(std::int64_t a, std::int64_t b) {
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) + static_cast<std::uint64_t>(b));
}

float be_float(const std::uint8_t* p) {
    const std::uint32_t u = std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | std::uint32_t{p[3]};
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}
void put_be_float(std::uint8_t* p, float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    p[0] = static_cast<std::uint8_t>(u >> 24);
    p[1] = static_cast<std::uint8_t>(u >> 16);
    p[2] = static_cast<std::uint8_t>(u >> 8);
    p[3] = static_cast<std::uint8_t>(u);
}

// A range in whole millimetres, as troupe-view rounds it; false for one that is not a sane range.
bool to_mm(float r, std::int64_t& mm) {
    if (!std::isfinite(r) || r < 0.0f || r > 1.0e6f) return false;
    mm = static_cast<std::int64_t>(std::round(static_cast<double>(r) * 1000.0));
    return true;
}
float from_mm(std::int64_t mm) { return static_cast<float>(static_cast<double>(mm) / 1000.0); }

// The beam troupe-view calls nearest (scene.cpp): the first strictly below max_range_m and every later one; -1 none.
int nearest_beam(const float* r, int count, float max_range_m) {
    float nearest = max_range_m;
    int at = -1;
    for (int i = 0; i < count; ++i)
        if (r[i] < nearest) {
            nearest = r[i];
            at = i;
        }
    return at;
}

std::int64_t predicted(const std::int64_t* q, int i) { return i == 0 ? 0 : i == 1 ? q[0] : 2 * q[i - 1] - q[i - 2]; }

// zlib at kLevel with one stream kept for every block: the same bytes as compress2, without
// allocating and freeing its quarter-megabyte state twice a block (freed, glibc hands it back with
// madvise, and the TLB shootdown that takes interrupts every thread of the process).
class Deflater {
public:
    Deflater() {
        if (deflateInit(&z_, kLevel) != Z_OK) throw std::runtime_error("zlib could not start");
    }
    ~Deflater() { deflateEnd(&z_); }
    Deflater(const Deflater&) = delete;
    Deflater& operator=(const Deflater&) = delete;

    std::vector<std::uint8_t> all(const std::vector<std::uint8_t>& in) {
        std::vector<std::uint8_t> out(deflateBound(&z_, static_cast<uLong>(in.size())));
        if (deflateReset(&z_) != Z_OK) throw std::runtime_error("zlib could not compress a block");
        z_.next_in = const_cast<Bytef*>(in.data());
        z_.avail_in = static_cast<uInt>(in.size());
        z_.next_out = out.data();
        z_.avail_out = static_cast<uInt>(out.size());
        if (deflate(&z_, Z_FINISH) != Z_STREAM_END) throw std::runtime_error("zlib could not compress a block");
        out.resize(out.size() - z_.avail_out);
        return out;
    }

private:
    z_stream z_{};
};

// Reads varints and bytes out of a block's raw events, every read bounded.
class Cursor {
public:
    Cursor(const std::uint8_t* p, std::size_t n, const std::string& where) : p_(p), n_(n), where_(where) {}
    bool done() const { return at_ == n_; }
    std::size_t position() const { return at_; }
    std::uint8_t byte() {
        need(1);
        return p_[at_++];
    }
    std::uint64_t varint() {
        std::uint64_t v = 0;
        for (int shift = 0; shift < 64; shift += 7) {
            const std::uint8_t b = byte();
            v |= std::uint64_t{b & 0x7Fu} << shift;
            if ((b & 0x80) == 0) return v;
        }
        fail("a number runs on");
    }
    std::uint64_t bounded(std::uint64_t limit, const char* what) {
        const std::uint64_t v = varint();
        if (v > limit) fail(std::string(what) + " out of range");
        return v;
    }
    const std::uint8_t* bytes(std::size_t n) {
        need(n);
        const std::uint8_t* p = p_ + at_;
        at_ += n;
        return p;
    }
    [[noreturn]] void fail(const std::string& why) const { throw FormatError(where_ + ": " + why); }

private:
    void need(std::size_t n) const {
        if (n > n_ - at_) fail("an event runs past its block");
    }
    const std::uint8_t* p_;
    std::size_t n_;
    std::size_t at_ = 0;
    const std::string& where_;
};

}  // namespace

struct Writer::Impl {
    std::FILE* f = nullptr;
    std::string path;
    std::vector<std::uint8_t> meta, laser, table;    // the block's event heads, its scans' residuals, its snapshot table
    std::vector<std::vector<std::uint8_t>> bodies;   // per channel, its messages' bytes, one after another
    std::size_t raw_bytes = 0;
    std::uint32_t event_count = 0;
    int snapshots = 0;
    std::int64_t last_timestamp_us = 0;
    std::unordered_map<std::string, std::uint32_t> channels;
    std::vector<std::vector<std::uint8_t>> last_body;  // per channel, its last message this block
    std::vector<std::uint8_t> body;
    std::vector<std::int64_t> q;
    std::vector<float> ranges;

    // Blocks are compressed and written on a thread of their own, at most kQueued waiting.
    static constexpr std::size_t kQueued = 4;
    struct Pending {
        int snapshots;
        std::vector<std::uint8_t> table, events;
    };
    std::mutex mutex;
    std::condition_variable changed;
    std::deque<Pending> queue;
    bool busy = false, closing = false;
    std::string error;  // the writing thread's, "" while all is well
    std::thread thread;
    Deflater deflater;  // the writing thread's

    void check() {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error.empty()) throw std::runtime_error(error);
    }

    // Hands the block under way to the writing thread.
    void end_block() {
        if (event_count == 0) return;
        Pending p{snapshots, std::move(table), {}};
        put_varint(p.events, bodies.size());
        put_varint(p.events, meta.size());
        put_varint(p.events, laser.size());
        for (const auto& b : bodies) put_varint(p.events, b.size());
        p.events.insert(p.events.end(), meta.begin(), meta.end());
        p.events.insert(p.events.end(), laser.begin(), laser.end());
        for (const auto& b : bodies) p.events.insert(p.events.end(), b.begin(), b.end());
        {
            std::unique_lock<std::mutex> lock(mutex);
            changed.wait(lock, [&] { return queue.size() < kQueued || !error.empty(); });
            if (!error.empty()) throw std::runtime_error(error);
            queue.push_back(std::move(p));
        }
        changed.notify_all();
        meta.clear();
        laser.clear();
        bodies.clear();
        table.clear();
        raw_bytes = 0;
        event_count = 0;
        snapshots = 0;
        last_timestamp_us = 0;
        channels.clear();
        last_body.clear();
    }

    void write_block(const Pending& p) {
        const std::vector<std::uint8_t> t = deflater.all(p.table), e = deflater.all(p.events);
        std::vector<std::uint8_t> head;
        put_u32(head, kBlockMagic);
        put_u32(head, static_cast<std::uint32_t>(p.snapshots));
        put_u32(head, static_cast<std::uint32_t>(t.size()));
        put_u32(head, static_cast<std::uint32_t>(p.table.size()));
        put_u32(head, static_cast<std::uint32_t>(e.size()));
        put_u32(head, static_cast<std::uint32_t>(p.events.size()));
        uLong crc = crc32(0L, t.data(), static_cast<uInt>(t.size()));
        crc = crc32(crc, e.data(), static_cast<uInt>(e.size()));
        put_u32(head, static_cast<std::uint32_t>(crc));
        if (std::fwrite(head.data(), 1, head.size(), f) != head.size() || std::fwrite(t.data(), 1, t.size(), f) != t.size() ||
            std::fwrite(e.data(), 1, e.size(), f) != e.size() || std::fflush(f) != 0)
            throw std::runtime_error(path + ": cannot write the recording");
    }

    void run() {
        std::unique_lock<std::mutex> lock(mutex);
        while (true) {
            changed.wait(lock, [&] { return !queue.empty() || closing; });
            if (queue.empty()) return;
            Pending p = std::move(queue.front());
            queue.pop_front();
            busy = true;
            lock.unlock();
            std::string why;
            try {
                write_block(p);
            } catch (const std::exception& e) {
                why = e.what();
            }
            lock.lock();
            busy = false;
            if (!why.empty() && error.empty()) error = why;
            changed.notify_all();
        }
    }

    // Waits until every block handed over is written.
    void drain() {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return (queue.empty() && !busy) || !error.empty(); });
        if (!error.empty()) throw std::runtime_error(error);
    }
};

Writer::Writer(const std::string& path) : impl_(new Impl) {
    impl_->path = path;
    impl_->f = std::fopen(path.c_str(), "wb");
    if (impl_->f == nullptr || std::fwrite(kFileMagic, 1, sizeof kFileMagic, impl_->f) != sizeof kFileMagic) {
        if (impl_->f) std::fclose(impl_->f);
        delete impl_;
        throw std::runtime_error(path + ": cannot write the log");
    }
    impl_->thread = std::thread([m = impl_] { m->run(); });
}

Writer::~Writer() {
    try {
        impl_->end_block();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "troupe: %s\n", e.what());
    }
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->closing = true;
    }
    impl_->changed.notify_all();
    impl_->thread.join();
    if (!impl_->error.empty()) std::fprintf(stderr, "troupe: %s\n", impl_->error.c_str());
    std::fclose(impl_->f);
    delete impl_;
}

void Writer::flush() {
    impl_->end_block();
    impl_->drain();
}

void Writer::write(const std::string& channel, const void* data, std::size_t size, std::int64_t timestamp_us, const EventHint& hint) {
    Impl& m = *impl_;
    if (hint.snapshot && (m.snapshots >= kSnapshotsPerBlock || m.raw_bytes > kMaxBlockBytes / 4)) m.end_block();
    if (m.raw_bytes > kMaxBlockBytes / 2) m.end_block();  // a block of no snapshots stays bounded too
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    if (hint.snapshot) {
        const std::size_t at = m.table.size();
        m.table.resize(at + kTableEntryBytes);
        std::memcpy(&m.table[at], &hint.step, 8);
        std::memcpy(&m.table[at + 8], &hint.sim_time_s, 8);
        std::memcpy(&m.table[at + 16], &hint.util_final, 8);
        std::memcpy(&m.table[at + 24], &m.event_count, 4);
        ++m.snapshots;
    }
    // A laser is coded only when every range is one (finite, not negative) and the scan lies inside the message.
    bool laser = hint.laser_offset >= 8 && hint.laser_count > 0 &&
                 static_cast<std::size_t>(hint.laser_offset) + 4 * static_cast<std::size_t>(hint.laser_count) <= size;
    if (laser) {
        m.q.resize(static_cast<std::size_t>(hint.laser_count));
        for (int i = 0; i < hint.laser_count && laser; ++i) laser = to_mm(be_float(bytes + hint.laser_offset + 4 * i), m.q[static_cast<std::size_t>(i)]);
    }
    m.body.assign(bytes, bytes + size);
    int nearest = -1;
    if (laser) {
        std::vector<float>& r = m.ranges;
        r.resize(static_cast<std::size_t>(hint.laser_count));
        for (int i = 0; i < hint.laser_count; ++i) r[static_cast<std::size_t>(i)] = be_float(bytes + hint.laser_offset + 4 * i);
        nearest = nearest_beam(r.data(), hint.laser_count, be_float(bytes + hint.laser_offset - 8));
        m.body.erase(m.body.begin() + hint.laser_offset, m.body.begin() + hint.laser_offset + 4 * hint.laser_count);
    }
    std::uint8_t flags = laser ? kLaser : 0;
    const auto [it, fresh] = m.channels.emplace(channel, static_cast<std::uint32_t>(m.channels.size()));
    if (fresh) {
        m.bodies.emplace_back();
        m.last_body.emplace_back();
    }
    auto& last = m.last_body[it->second];
    if (last.size() == m.body.size()) flags |= kRuns;
    std::vector<std::uint8_t>& meta = m.meta;
    meta.push_back(flags);
    put_varint(meta, it->second);
    if (fresh) {
        put_varint(meta, channel.size());
        meta.insert(meta.end(), channel.begin(), channel.end());
    }
    put_varint(meta, zigzag(timestamp_us - m.last_timestamp_us));
    m.last_timestamp_us = timestamp_us;
    put_varint(meta, size);
    if (laser) {
        put_varint(meta, static_cast<std::uint64_t>(hint.laser_offset));
        put_varint(meta, static_cast<std::uint64_t>(hint.laser_count));
        put_varint(meta, static_cast<std::uint64_t>(nearest + 1));
        for (int i = 0; i < hint.laser_count; ++i) put_varint(m.laser, zigzag(m.q[static_cast<std::size_t>(i)] - predicted(m.q.data(), i)));
    }
    std::vector<std::uint8_t>& out = m.bodies[it->second];
    if (flags & kRuns) {
        // Against the channel's last message: runs of bytes unchanged, then of new bytes.
        const std::size_t n = m.body.size();
        const std::uint8_t* now = m.body.data();
        const std::uint8_t* was = last.data();
        std::size_t i = 0;
        while (i < n) {
            const std::size_t same_from = i;
            while (i < n && now[i] == was[i]) ++i;
            const std::size_t new_from = i;
            // A run of new bytes ends where three bytes in a row are unchanged.
            while (i < n && !(now[i] == was[i] && (i + 1 >= n || now[i + 1] == was[i + 1]) && (i + 2 >= n || now[i + 2] == was[i + 2]))) ++i;
            put_varint(out, new_from - same_from);
            put_varint(out, i - new_from);
            out.insert(out.end(), now + new_from, now + i);
        }
    } else {
        out.insert(out.end(), m.body.begin(), m.body.end());
    }
    m.raw_bytes += size;
    last.swap(m.body);
    ++m.event_count;
}

bool is_compact(std::FILE* f) {
    char head[sizeof kFileMagic] = {};
    const bool yes = std::fread(head, 1, sizeof head, f) == sizeof head && std::memcmp(head, kFileMagic, sizeof head) == 0;
    fseeko(f, 0, SEEK_SET);
    return yes;
}

Reader::Reader(std::FILE* f, std::string path) : f_(f), path_(std::move(path)) {
    if (!is_compact(f_)) throw FormatError(path_ + ": not a compact recording");
    fseeko(f_, sizeof kFileMagic, SEEK_SET);
}

namespace {

struct Head {
    std::uint32_t snapshots, table_z, table_raw, events_z, events_raw, crc;
};

std::vector<std::uint8_t> inflate_all(const std::vector<std::uint8_t>& in, std::uint32_t raw, const std::string& where) {
    std::vector<std::uint8_t> out(raw);
    uLongf n = raw;
    if (uncompress(out.data(), &n, in.data(), static_cast<uLong>(in.size())) != Z_OK || n != raw)
        throw FormatError(where + ": its data does not decompress");
    return out;
}

}  // namespace

bool Reader::next_head(BlockHead& out) {
    const long long offset = ftello(f_);
    const std::string where = path_ + ": block at byte " + std::to_string(offset);
    std::uint8_t b[kHeadBytes];
    const std::size_t got = std::fread(b, 1, sizeof b, f_);
    if (got == 0) return false;
    if (got < sizeof b) return false;  // cut short: the writer stopped mid-block
    if (get_u32(b) != kBlockMagic) throw FormatError(where + ": not a block (the file is damaged)");
    const Head h{get_u32(b + 4), get_u32(b + 8), get_u32(b + 12), get_u32(b + 16), get_u32(b + 20), get_u32(b + 24)};
    if (h.table_raw != h.snapshots * kTableEntryBytes || h.table_z > kMaxBlockBytes || h.events_z > kMaxBlockBytes ||
        h.events_raw > kMaxBlockBytes || h.snapshots > kMaxBlockBytes / kTableEntryBytes)
        throw FormatError(where + ": its head gives impossible lengths (the file is damaged)");
    std::vector<std::uint8_t> t(h.table_z);
    if (std::fread(t.data(), 1, t.size(), f_) != t.size()) return false;
    // The events are skipped unread, but a block cut short is not indexed.
    if (fseeko(f_, h.events_z, SEEK_CUR) != 0) return false;
    {
        const long long end = ftello(f_);
        if (fseeko(f_, 0, SEEK_END) != 0) return false;
        const long long size = ftello(f_);
        if (size < end) return false;
        fseeko(f_, end, SEEK_SET);
    }
    const std::vector<std::uint8_t> table = inflate_all(t, h.table_raw, where);
    out.offset = offset;
    out.snapshots.resize(h.snapshots);
    for (std::uint32_t i = 0; i < h.snapshots; ++i) {
        SnapshotEntry& s = out.snapshots[i];
        const std::uint8_t* p = table.data() + i * kTableEntryBytes;
        std::memcpy(&s.step, p, 8);
        std::memcpy(&s.sim_time_s, p + 8, 8);
        std::memcpy(&s.util_final, p + 16, 8);
        std::memcpy(&s.event, p + 24, 4);
    }
    return true;
}

void Reader::read_block(long long offset, std::vector<Event>& events) {
    const std::string where = path_ + ": block at byte " + std::to_string(offset);
    events.clear();
    std::uint8_t b[kHeadBytes];
    if (fseeko(f_, offset, SEEK_SET) != 0 || std::fread(b, 1, sizeof b, f_) != sizeof b) throw FormatError(where + ": cut short");
    if (get_u32(b) != kBlockMagic) throw FormatError(where + ": not a block (the file is damaged)");
    const Head h{get_u32(b + 4), get_u32(b + 8), get_u32(b + 12), get_u32(b + 16), get_u32(b + 20), get_u32(b + 24)};
    if (h.table_z > kMaxBlockBytes || h.events_z > kMaxBlockBytes || h.events_raw > kMaxBlockBytes)
        throw FormatError(where + ": its head gives impossible lengths (the file is damaged)");
    std::vector<std::uint8_t> t(h.table_z), z(h.events_z);
    if (std::fread(t.data(), 1, t.size(), f_) != t.size() || std::fread(z.data(), 1, z.size(), f_) != z.size())
        throw FormatError(where + ": cut short");
    uLong crc = crc32(0L, t.data(), static_cast<uInt>(t.size()));
    crc = crc32(crc, z.data(), static_cast<uInt>(z.size()));
    if (static_cast<std::uint32_t>(crc) != h.crc) throw FormatError(where + ": its checksum does not match (the file is damaged)");
    const std::vector<std::uint8_t> raw = inflate_all(z, h.events_raw, where);
    decode_events(raw.data(), raw.size(), where, events);
}

void decode_events(const std::uint8_t* data, std::size_t size, const std::string& where, std::vector<Event>& events) {
    events.clear();
    struct View {
        const std::uint8_t* p;
        std::size_t n;
        const std::uint8_t* data() const { return p; }
        std::size_t size() const { return n; }
    } raw{data, size};
    Cursor head(raw.data(), raw.size(), where);
    const std::uint64_t channels = head.bounded(raw.size(), "a channel count");
    const std::uint64_t meta_size = head.bounded(raw.size(), "a length"), laser_size = head.bounded(raw.size(), "a length");
    // Each channel's name is spelt out in the meta part (three bytes at the least), so a block
    // cannot name more channels than that part could hold: a small file cannot ask for gigabytes.
    if (channels > meta_size / 3 + 1) head.fail("more channels than its events could name");
    std::vector<std::uint64_t> body_sizes(channels);
    std::uint64_t total = meta_size + laser_size;
    for (auto& n : body_sizes) {
        n = head.bounded(raw.size(), "a length");
        total += n;
    }
    const std::size_t start = raw.size() - (total <= raw.size() ? total : 0);
    if (total > raw.size() || head.position() != start) head.fail("its parts do not add up");
    Cursor c(raw.data() + start, meta_size, where), lc(raw.data() + start + meta_size, laser_size, where);
    std::vector<Cursor> bc;
    bc.reserve(channels);
    for (std::uint64_t i = 0, at = start + meta_size + laser_size; i < channels; at += body_sizes[i], ++i)
        bc.emplace_back(raw.data() + at, body_sizes[i], where);
    std::vector<std::string> names;
    std::vector<std::vector<std::uint8_t>> last;  // per channel, its last body
    std::int64_t timestamp_us = 0;
    std::uint64_t decoded = 0;
    std::vector<std::int64_t> q;
    while (!c.done()) {
        Event e;
        const std::uint8_t flags = c.byte();
        if (flags & ~(kRuns | kLaser)) c.fail("an event of unknown kind");
        const std::uint64_t id = c.bounded(names.size(), "a channel");
        if (id == names.size()) {
            if (id >= channels) c.fail("a channel past the block's count");
            const std::uint64_t n = c.bounded(kMaxChannelBytes, "a channel name's length");
            const std::uint8_t* p = c.bytes(n);
            names.emplace_back(reinterpret_cast<const char*>(p), n);
            last.emplace_back();
        }
        e.channel = names[id];
        timestamp_us = wrapping_add(timestamp_us, unzigzag(c.varint()));
        e.timestamp_us = timestamp_us;
        const std::uint64_t size = c.bounded(kMaxBlockBytes, "an event's length");
        decoded += size;  // the writer cuts a block before its messages pass half the bound
        if (decoded > 2ull * kMaxBlockBytes) c.fail("its messages add up to more than a block holds");
        std::uint64_t offset_b = 0, count = 0, nearest = 0;
        if (flags & kLaser) {
            offset_b = c.bounded(size, "a scan's place");
            count = c.bounded(size / 4, "a scan's length");
            if (offset_b < 8 || offset_b + 4 * count > size) c.fail("a scan outside its message");
            nearest = c.bounded(count, "a nearest beam");
            q.resize(count);
            for (std::uint64_t i = 0; i < count; ++i) {
                q[i] = wrapping_add(predicted(q.data(), static_cast<int>(i)), unzigzag(lc.varint()));
                if (q[i] < 0 || q[i] > 1000000000) c.fail("a range out of range");
            }
        }
        const std::size_t body_size = size - 4 * count;
        std::vector<std::uint8_t>& prev = last[id];
        if (flags & kRuns) {
            if (prev.size() != body_size) c.fail("a change against no like message");
            for (std::size_t at = 0; at < body_size;) {
                const std::uint64_t same = bc[id].bounded(body_size - at, "a run");
                const std::uint64_t fresh = bc[id].bounded(body_size - at - same, "a run");
                if (same + fresh == 0) c.fail("a run of nothing");
                const std::uint8_t* bytes = bc[id].bytes(fresh);
                if (fresh > 0) std::memcpy(prev.data() + at + same, bytes, fresh);
                at += same + fresh;
            }
        } else {
            const std::uint8_t* body = bc[id].bytes(body_size);
            prev.assign(body, body + body_size);
        }
        e.data.resize(size);
        if (flags & kLaser) {
            std::memcpy(e.data.data(), prev.data(), offset_b);
            std::vector<float> r(count);
            for (std::uint64_t i = 0; i < count; ++i) r[i] = from_mm(q[i]);
            const float max_range_m = be_float(prev.data() + offset_b - 8);
            const int want = static_cast<int>(nearest) - 1;
            if (want >= 0 && nearest_beam(r.data(), static_cast<int>(count), max_range_m) != want)
                r[static_cast<std::size_t>(want)] = std::nextafter(r[static_cast<std::size_t>(want)], -std::numeric_limits<float>::infinity());
            for (std::uint64_t i = 0; i < count; ++i) put_be_float(e.data.data() + offset_b + 4 * i, r[i]);
            std::memcpy(e.data.data() + offset_b + 4 * count, prev.data() + offset_b, body_size - offset_b);
        } else if (body_size > 0) {
            std::memcpy(e.data.data(), prev.data(), body_size);
        }
        events.push_back(std::move(e));
    }
}

}  // namespace troupe::compact_log
