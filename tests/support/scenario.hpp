// What every scenario test needs: a scratch folder, a port of its own, the
// built programs, and reading back the results file.
#pragma once

#include "child_process.hpp"
#include "lcm_lanes.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <chrono>
#include <fstream>
#include <thread>
#include <string>

namespace troupe::test {

using troupe::Process;

namespace fs = std::filesystem;
using nlohmann::json;

inline const std::string kBin = TROUPE_BIN_DIR;

inline std::string test_name() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return std::string(info->test_suite_name()) + "." + info->name();
}

// A port of the test's own (stable per test name), so tests never share one
// even on the host, and a scratch folder for its files.
struct Scene {
    std::string name = test_name();
    fs::path dir;
    int port;

    Scene() {
        std::size_t h = std::hash<std::string>{}(name);
        // Below Linux's ephemeral ports (32768 and up): a socket some process binds there
        // implicitly (every send socket does) would otherwise take one of the test's lane ports.
        port = 10000 + static_cast<int>(h % 21000);
        dir = fs::temp_directory_path() / ("troupe-scenario-" + name + "-" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~Scene() {
        // Kept when the test failed, for its logs and results.
        if (!::testing::Test::HasFailure()) fs::remove_all(dir);
    }
    // The base URL of the test's trial number `trial`: each trial's lanes take the ports above its base.
    std::string url(int trial = 0) const {
        return "udpm://239.255.76.67:" + std::to_string(port + trial * troupe::kPortsPerTrial) + "?ttl=0";
    }
    std::string path(const std::string& file) const { return (dir / file).string(); }
    std::string log() const { return path("log.txt"); }

    std::string write_world(const std::string& file, const std::string& text) const {
        std::ofstream(path(file)) << text;
        return path(file);
    }
    json results(const std::string& file) const {
        std::ifstream in(path(file));
        EXPECT_TRUE(in.good()) << "no results file " << path(file) << "\n" << log_text();
        json j;
        if (in) in >> j;
        return j;
    }
    // The whole of a file in the scratch folder ("" when absent).
    std::string text_of(const std::string& file) const {
        std::ifstream in(path(file));
        return std::string(std::istreambuf_iterator<char>(in), {});
    }
    std::string log_text() const { return text_of("log.txt"); }
    static std::string text_of_file(const std::string& path) {
        std::ifstream in(path);
        return std::string(std::istreambuf_iterator<char>(in), {});
    }
    // Waits until the log holds text; false after timeout.
    bool wait_for_log(const std::string& text, std::chrono::milliseconds timeout) const {
        const auto until = std::chrono::steady_clock::now() + timeout;
        while (std::chrono::steady_clock::now() < until) {
            if (log_text().find(text) != std::string::npos) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        return false;
    }
};

// env1 as shipped, and a copy of it in the scene with another time limit, so a scenario stays within seconds.
inline const std::string kEnv1 = std::string(TROUPE_SOURCE_DIR) + "/worlds/env1.yaml";
inline std::string env1_with_limit(const Scene& s, double time_limit_s) {
    std::string text = Scene::text_of_file(kEnv1);
    const auto at = text.find("time_limit_s:");
    text.replace(at, text.find('\n', at) - at, "time_limit_s: " + std::to_string(time_limit_s));
    return s.write_world("env1.yaml", text);
}

// A results file less what only the transport knows (its mode, wall times, counters, where the world
// file was): what is left is the trial itself, to compare between engines or ways of waiting.
inline json trial_of(json results) {
    for (const char* key : {"mode", "wall_time_s", "stepping_wall_time_s", "counters", "world_file"}) results.erase(key);
    return results;
}

}  // namespace troupe::test
