// libFuzzer: Stage world files (server/io/stage_syntax.cpp, stage_world.cpp).
// Whatever the text, the converter either gives YAML text or throws
// WorldFileError naming the file and line; the YAML it gives always parses,
// and troupe's loader either loads it (then it is stepped a little) or says why.
// Includes are refused here: the fuzzer reads no files.
#include "stage_world.hpp"
#include "trial.hpp"
#include "world_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    troupe::StageConvertOptions options;
    options.limits.allow_includes = false;
    options.limits.max_entities = 20'000;  // each input converts in well under the fuzzer's timeout
    troupe::StageConversion c;
    try {
        c = troupe::convert_stage_world_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz.world", "/nonexistent", options);
    } catch (const troupe::WorldFileError&) {
        return 0;
    }
    try {
        YAML::Load(c.yaml);
    } catch (const YAML::Exception&) {
        std::abort();  // the converter wrote text that is not YAML
    }
    troupe::WorldDef w;
    try {
        w = troupe::load_world_text(c.yaml, "fuzz.world (as YAML)");
    } catch (const troupe::WorldFileError&) {
        return 0;
    }
    if (w.robots.size() + w.pucks.size() > 2000) return 0;
    troupe::Trial trial(w, 1);
    trial.start();
    for (int k = 0; k < 5 && !trial.finished(); ++k) trial.step();
    return 0;
}
