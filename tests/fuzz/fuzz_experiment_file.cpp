// libFuzzer: experiment files (with the study's worlds at hand), loaded
// strictly and expanded into their trials.
#include "experiment.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const auto e = troupe::run::load_experiment_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml",
                                                         TROUPE_SOURCE_DIR "/tools/experiments");
        std::size_t cells = e.worlds.size() * e.algorithms.size() * e.params.size() * e.robots.size() * e.conditions.size() *
                            e.readings.size() * e.layouts.size();
        if (cells * static_cast<std::size_t>(e.trials) <= 100000) (void)troupe::run::expand(e, "fuzz");
    } catch (const troupe::run::ExperimentFileError&) {
    }
    return 0;
}
