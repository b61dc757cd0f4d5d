// libFuzzer: controller parameter files. A file the loader takes drives every
// algorithm's controller through a few decisions.
#include "controller.hpp"
#include "params.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

using namespace troupe::client;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    ControllerParams p;
    try {
        p = load_params_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
    } catch (const ParamsFileError&) {
        return 0;
    }
    Readings r;
    r.laser.min_angle_rad = -1.5707963;
    r.laser.resolution_rad = 0.0174533;
    r.laser.ranges_m.assign(181, 0.5f);
    r.blobs.push_back({PuckColour::Green, 0.8, 0.2, 100, 160});
    for (const std::string& algorithm : algorithm_names()) {
        Controller c("robot0", make_algorithm(algorithm, p), p, {0.0, 1.0, 0.0, 8.0}, 1);
        for (int k = 0; k < 30; ++k) (void)c.step(r);
    }
    return 0;
}
