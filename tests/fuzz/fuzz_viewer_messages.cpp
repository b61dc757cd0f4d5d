// libFuzzer: what troupe-view takes off the wire (geometry, snapshots, status,
// a robot's readings and state) fed to its Scene, then a frame built for a page
// that selected a robot and shows the lasers. The first byte picks the channel.
#include "scene.hpp"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    static const char* const channels[] = {"TROUPE/GEOMETRY", "TROUPE/WORLD", "TROUPE/STATUS", "TROUPE/robot0/DATA",
                                           "TROUPE/robot0/STATE", "TROUPE//DATA", "TROUPE/x/y/STATE"};
    troupe::view::Scene scene("TROUPE");
    // Several messages in one input: each a length byte, a channel byte, then its bytes.
    std::size_t at = 0;
    while (at + 2 <= size) {
        const std::size_t len = data[at];
        const char* channel = channels[data[at + 1] % 7];
        at += 2;
        const std::size_t n = std::min(len * 8, size - at);
        scene.take(channel, data + at, n, static_cast<double>(at));
        at += n;
    }
    // As troupe-view sends them (bytes that are not UTF-8 replaced).
    constexpr auto replace = nlohmann::json::error_handler_t::replace;
    (void)scene.frame_json({0, true}, false).dump(-1, ' ', false, replace);
    (void)scene.geometry_json().dump(-1, ' ', false, replace);
    (void)scene.util_json().dump(-1, ' ', false, replace);
    return 0;
}
