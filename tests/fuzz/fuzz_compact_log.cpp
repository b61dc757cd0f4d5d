// libFuzzer: a compact recording (common/compact_log.hpp) as troupe-view reads
// it. First byte 0: the rest is the file, indexed and every snapshot loaded
// into a Scene (a damaged block must be an error, never a crash). Otherwise:
// the rest is one block's raw events, decoded past the checksum and zlib that
// would stop most mutations of a whole file.
#include "compact_log.hpp"
#include "log_index.hpp"
#include "scene.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    if (data[0] != 0) {
        std::vector<troupe::compact_log::Event> events;
        try {
            troupe::compact_log::decode_events(data + 1, size - 1, "input", events);
        } catch (const troupe::compact_log::FormatError&) {
        }
        return 0;
    }
    static const std::string path = "/tmp/fuzz-compact-log-" + std::to_string(::getpid()) + ".tlog";
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) return 0;
    std::fwrite(data + 1, 1, size - 1, f);
    std::fclose(f);
    try {
        troupe::view::LogIndex log(path, "TROUPE");
        troupe::view::Scene scene("TROUPE");
        for (std::size_t i = 0; i < log.snapshots().size() && i < 256; ++i) {
            log.load(i, scene);
            (void)scene.frame_json({0, true}, true);
        }
    } catch (const std::exception&) {
    }
    return 0;
}
