#include "results_writer.hpp"

#include "rng.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#ifndef TROUPE_VERSION
#define TROUPE_VERSION "unknown"
#endif

namespace troupe {

std::string results_json(const Simulation& sim, const TrialInfo& info) {
    using nlohmann::json;
    const SequentialUtility& m = sim.metric();
    const WorldDef& w = sim.world();

    json deposits = json::array();
    for (const Deposit& d : sim.deposits())
        deposits.push_back({{"step", d.step}, {"colour", name_of(d.colour)},
                            {"robot", w.robots[static_cast<std::size_t>(d.robot)].name}, {"puck", d.puck},
                            {"util_gain", d.util_gain}});

    json colours = json::object();
    for (Colour c : kColours) {
        std::int64_t completed = -1;  // the step of the colour's last deposit, once all are home
        int seen = 0;
        for (const Deposit& d : sim.deposits())
            if (d.colour == c && ++seen == m.total(c)) completed = d.step;
        if (m.total(c) == 0) completed = 0;
        colours[std::string(name_of(c))] = {{"total", m.total(c)}, {"home", m.home(c)},
                                            {"completed_step", completed < 0 ? json(nullptr) : json(completed)}};
    }

    json robots_final = json::array();
    for (int i = 0; i < sim.robot_count(); ++i) {
        const Pose2 pose = sim.robot_pose(i);
        robots_final.push_back({{"name", w.robots[static_cast<std::size_t>(i)].name}, {"x_m", pose.x_m},
                                {"y_m", pose.y_m}, {"yaw_rad", pose.yaw_rad}});
    }

    json out = {
        {"troupe_version", TROUPE_VERSION},
        {"world", w.name},
        {"world_file", info.world_file},
        {"world_hash", info.world_hash},
        {"seed", info.seed},
        {"mode", info.mode},
        {"complete", info.complete},
        {"end_reason", info.end_reason},
        {"steps", sim.step_index()},
        {"time_step_s", w.time_step_s},
        {"sim_time_s", sim.sim_time_s()},
        {"wall_time_s", info.wall_time_s},
        {"stepping_wall_time_s", info.stepping_wall_time_s},
        {"robots", w.robots.size()},
        {"robots_final", robots_final},
        {"util", m.util()},
        {"util_final", m.util_final()},
        {"colours", colours},
        {"deposits", deposits},
        {"counters", info.counters},
        {"robot_detaches", info.robot_detaches},
        {"state_hash", [&] { std::ostringstream s; s << std::hex << sim.state_hash(); return s.str(); }()},
    };
    return out.dump(2) + "\n";
}

void write_file_atomically(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) throw std::runtime_error(path + ": cannot write results: " + std::strerror(errno));
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0 &&
                    ::fsync(::fileno(f)) == 0;
    std::fclose(f);
    if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": cannot write results: " + why);
    }
}

std::string fnv1a64_hex_of_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    std::ostringstream hex;
    hex << std::hex << fnv1a64(text.str());
    return hex.str();
}

}  // namespace troupe
