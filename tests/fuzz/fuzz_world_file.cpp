// libFuzzer: world files. Whatever the text, the loader either gives a world
// or throws WorldFileError naming the file and key; a world it gives can be
// simulated for a few steps.
#include "trial.hpp"
#include "world_loader.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    troupe::WorldDef w;
    try {
        w = troupe::load_world_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
    } catch (const troupe::WorldFileError&) {
        return 0;
    }
    if (w.robots.size() + w.pucks.size() + w.objects.size() > 2000) return 0;  // loads; too big to step here
    troupe::Trial trial(w, 1);
    trial.start();
    for (int k = 0; k < 5 && !trial.finished(); ++k) trial.step();
    return 0;
}
