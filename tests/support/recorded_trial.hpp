// An env1 trial of four Timer robots (seed 7) run in process and recorded in a
// format of `troupe-run --record-format`, for the recording tests; and what a
// page sees of a recording at one of its snapshots.
#pragma once

#include "log_index.hpp"
#include "scene.hpp"
#include "trial_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <unistd.h>

namespace troupe::test {

// The trial's folder (results.json and the recording); time_limit_s 0 keeps the world's.
inline std::filesystem::path recorded_env1_trial(const std::string& format, double time_limit_s = 0) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("troupe-recorded-" + std::to_string(::getpid()) + "-" + format + "-" +
                                                      std::to_string(static_cast<int>(time_limit_s)));
    fs::remove_all(dir);
    run::TrialSpec spec;
    spec.world = TROUPE_SOURCE_DIR "/worlds/env1.yaml";
    spec.world_name = "env1";
    spec.algorithm = "timer";
    spec.seed = 7;
    spec.time_limit_s = time_limit_s;
    spec.key = "k";
    run::RunOptions opt{"inprocess"};
    opt.record = true;
    opt.record_format = format;
    EXPECT_TRUE(run::run_trial(spec, dir.string(), opt, std::atomic<bool>{false}).ok);
    return dir;
}

inline nlohmann::json results_of(const std::filesystem::path& dir) {
    std::ifstream in(dir / "results.json");
    return nlohmann::json::parse(in);
}

// What a page sees at snapshot i: the frame with every laser drawn, and each robot clicked.
inline nlohmann::json seen_at(view::LogIndex& log, std::size_t i, int robots) {
    view::Scene scene("TROUPE");
    log.load(i, scene);
    nlohmann::json out = {{"frame", scene.frame_json({-1, true}, true)}};
    for (int r = 0; r < robots; ++r) out["robot" + std::to_string(r)] = scene.frame_json({r, false}, true);
    return out;
}

// Checks that recording b of a trial replays as recording a of it: the same snapshots (step,
// simulated time, Util), the same page at every step in order, then at each of seeks in turn.
inline void expect_replays_alike(view::LogIndex& a, view::LogIndex& b, const std::vector<std::size_t>& seeks) {
    ASSERT_EQ(a.snapshots().size(), b.snapshots().size());
    EXPECT_EQ(a.util_history(), b.util_history());
    for (std::size_t i = 0; i < a.snapshots().size(); ++i) {
        ASSERT_EQ(a.snapshots()[i].step, b.snapshots()[i].step);
        ASSERT_EQ(a.snapshots()[i].sim_time_s, b.snapshots()[i].sim_time_s);
    }
    for (std::size_t i = 0; i < a.snapshots().size(); ++i) ASSERT_EQ(seen_at(a, i, 4), seen_at(b, i, 4)) << "snapshot " << i;
    for (std::size_t i : seeks) ASSERT_EQ(seen_at(a, i, 4), seen_at(b, i, 4)) << "snapshot " << i << " (a seek)";
}

}  // namespace troupe::test
