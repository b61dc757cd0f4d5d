// libFuzzer: an events: list, on a fixed small world, loaded strictly, and
// when it loads, applied over the whole (short) trial.
#include "trial.hpp"
#include "world_loader.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string world = R"(name: fuzz
time_limit_s: 10
arena: {width_m: 6, height_m: 6}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}
pucks: {list: [{x_m: 3, y_m: 3, colour: red}, {x_m: 4, y_m: 3, colour: green}, {x_m: 4, y_m: 4, colour: blue}]}
robots:
  - {name: robot0, x_m: 5, y_m: 2, heading_deg: 180}
  - {name: robot1, x_m: 5, y_m: 4, heading_deg: 180}
events:
)";
    troupe::WorldDef w;
    try {
        w = troupe::load_world_text(world + std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
    } catch (const troupe::WorldFileError&) {
        return 0;
    }
    troupe::Trial trial(w, 1);
    trial.start();
    while (!trial.finished()) {
        for (int i = 0; i < trial.sim().robot_count(); ++i) trial.set_command(i, {0.2, 0.3, troupe::GripperAction::Close}, "walk");
        trial.step();
    }
    return 0;
}
