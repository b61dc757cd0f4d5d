// libFuzzer: a re-simulation recording (common/resim_format.hpp) as troupe-view
// reads it. First byte 0: the rest is a header's JSON; 1: the rest is a step's
// inputs, described, compared and given to an env1 trial as a replay gives an
// end's; 2: the rest is a whole .trec, indexed, its first steps re-simulated
// and shown. A damaged or hostile recording must be an error, never a crash,
// a hang or undefined behaviour.
#include "log_index.hpp"
#include "resim_playback.hpp"
#include "resim_recording.hpp"
#include "scene.hpp"
#include "world_loader.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const std::vector<std::uint8_t> rest(data + 1, data + size);
    if (data[0] == 0) {
        try {
            (void)troupe::ResimHeader::from_json(rest, "input");
        } catch (const troupe::resim::ReplayError&) {
        }
        return 0;
    }
    if (data[0] == 1) {
        static const troupe::WorldDef world = troupe::load_world_file(TROUPE_SOURCE_DIR "/worlds/env1.yaml");
        static troupe::Trial trial(world, 1);
        std::vector<std::uint8_t> reversed(rest.rbegin(), rest.rend());
        (void)troupe::InputBytes::first_difference(rest, reversed);
        troupe::TrialEnd reason{};
        (void)troupe::InputBytes::ended_with(rest, reason);
        (void)troupe::InputBytes::give_until_end(rest, trial, reason);
        return 0;
    }
    if (data[0] != 2) return 0;
    static const std::string path = "/tmp/fuzz-resim-" + std::to_string(::getpid()) + ".trec";
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) return 0;
    std::fwrite(rest.data(), 1, rest.size(), f);
    std::fclose(f);
    try {
        troupe::view::LogIndex log(path, "TROUPE", nullptr, troupe::resimulator());
        troupe::view::Scene scene("TROUPE");
        for (std::size_t i = 0; i < log.snapshots().size() && i < 32; ++i) log.load(i, scene);
    } catch (const std::exception&) {
    }
    return 0;
}
