// troupe-import-stage: converts a Stage world file (.world) into a troupe
// world (YAML, docs/WORLDS.md) for a person to read and edit; what maps to
// what is in docs/STAGE.md. Warnings go to stderr; an error (something
// troupe cannot represent) names the Stage file, line and word, and exits 2.
#include "cli_parse.hpp"
#include "exit_status.hpp"
#include "main_guard.hpp"
#include "stage_world.hpp"
#include "world_loader.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

static int program_main(int argc, char** argv) {
    CLI::App app{"troupe-import-stage: converts a Stage world file (FILE.world) into a troupe world (YAML).\n"
                 "What maps to what: docs/STAGE.md. troupe-server and troupe-run also take a .world directly."};
    std::string world_path, out_path;
    bool check = true;
    app.add_option("world", world_path, "Stage world file")->required()->check(CLI::ExistingFile);
    app.add_option("--out", out_path, "The troupe world to write (YAML; default: standard output)");
    std::vector<double> home;
    app.add_option("--home", home, "The home when the Stage world names none: X_MIN,X_MAX,Y_MIN,Y_MAX in metres, troupe's frame "
                                   "(origin at the floor plan's lower-left corner)")
        ->delimiter(',')->expected(4);
    app.add_flag("!--no-check", check, "Do not load the result with troupe's world loader after converting");
    TROUPE_CLI_PARSE(app, argc, argv);

    namespace fs = std::filesystem;
    troupe::StageConvertOptions options;
    if (!home.empty()) options.home = troupe::RectDef{home[0], home[1], home[2], home[3]};
    options.image_base_dir = out_path.empty() ? fs::current_path().string() : fs::absolute(out_path).parent_path().string();
    troupe::StageConversion c;
    try {
        c = troupe::convert_stage_world_file(world_path, options);
    } catch (const troupe::WorldFileError& e) {
        std::fprintf(stderr, "troupe-import-stage: %s\n", e.what());
        return troupe::kExitUsage;
    }
    for (const std::string& w : c.warnings) std::fprintf(stderr, "%s\n", w.c_str());
    if (out_path.empty()) {
        std::fwrite(c.yaml.data(), 1, c.yaml.size(), stdout);
    } else {
        std::ofstream out(out_path, std::ios::binary);
        out << c.yaml;
        out.close();
        if (!out) {
            std::fprintf(stderr, "troupe-import-stage: cannot write '%s'\n", out_path.c_str());
            return troupe::kExitFailure;
        }
        std::fprintf(stderr, "troupe-import-stage: wrote %s\n", out_path.c_str());
    }
    // Loads what was written, as troupe-server would: a robot off the floor plan, say, is found now.
    if (check && !out_path.empty()) {
        try {
            troupe::load_world_file(out_path);
        } catch (const troupe::WorldFileError& e) {
            std::fprintf(stderr, "troupe-import-stage: the converted world does not load: %s\n", e.what());
            return troupe::kExitUsage;
        }
    }
    return troupe::kExitOk;
}

int main(int argc, char** argv) {
    return troupe::run_main("troupe-import-stage", [&] { return program_main(argc, argv); });
}
