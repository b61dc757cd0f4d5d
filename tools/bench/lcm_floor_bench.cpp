// troupe-bench-lcm-floor: the fastest lock-step round LCM allows here, with no
// simulation and no controller: one message of the size of a robot's readings
// to each robot process, one short reply from each, repeated. It is the floor
// the lock-step figures of docs/PERFORMANCE.md are measured against.
//
//   --lanes on:  each process hears its messages on its own port (a data lane),
//                replies go to one port only the "server" hears (the command lane)
//   --lanes off: every message on the one URL (every process hears everything)
#include "lcm_lanes.hpp"

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

// A message is a round number and padding; the reply echoes the round.
struct Counter {
    std::int64_t last = -1;
    int replies = 0;
    void on_reply(const lcm::ReceiveBuffer* rbuf, const std::string&) {
        std::int64_t round = 0;
        if (rbuf->data_size >= sizeof round) std::memcpy(&round, rbuf->data, sizeof round);
        if (round == last) ++replies;
    }
};

struct Echo {
    lcm::LCM* out;
    std::string reply_channel;
    bool quit = false;
    void on_data(const lcm::ReceiveBuffer* rbuf, const std::string&) {
        std::int64_t round = 0;
        std::memcpy(&round, rbuf->data, sizeof round);
        if (round < 0) { quit = true; return; }
        char reply[32] = {};
        std::memcpy(reply, &round, sizeof round);
        out->publish(reply_channel, reply, sizeof reply);
    }
};

int run_process(const std::string& base, const std::string& data_url, const std::string& cmd_url, int k) {
    lcm::LCM control(base);
    lcm::LCM data(data_url.empty() ? base : data_url);
    lcm::LCM command(cmd_url.empty() ? base : cmd_url);
    lcm::LCM& in = data_url.empty() ? control : data;
    Echo echo{cmd_url.empty() ? &control : &command, "R" + std::to_string(k) + "/CMD"};
    in.subscribe("R" + std::to_string(k) + "/DATA", &Echo::on_data, &echo);
    while (!echo.quit) in.handleTimeout(1000);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"troupe-bench-lcm-floor: LCM's lock-step round floor (one message out to each process, one reply back)"};
    int processes = 4, rounds = 20000, bytes = 900;
    std::string url = "udpm://239.255.76.67:7460?ttl=0", lanes = "on";
    app.add_option("--processes", processes, "Robot processes")->capture_default_str();
    app.add_option("--rounds", rounds, "Rounds")->capture_default_str();
    app.add_option("--bytes", bytes, "Bytes of each process's message")->capture_default_str();
    app.add_option("--lcm-url", url, "Base LCM URL")->capture_default_str();
    app.add_option("--lanes", lanes, "on: a data lane per process; off: one URL")->check(CLI::IsMember({"on", "off"}));
    CLI11_PARSE(app, argc, argv);
    const bool on = lanes == "on";
    const std::string cmd_url = on ? troupe::command_lane_url(url) : "";

    std::vector<pid_t> children;
    for (int k = 0; k < processes; ++k) {
        const pid_t pid = fork();
        if (pid == 0) _exit(run_process(url, on ? troupe::data_lane_url(url, k) : "", cmd_url, k));
        children.push_back(pid);
    }
    lcm::LCM control(url);
    std::unique_ptr<lcm::LCM> command = on ? std::make_unique<lcm::LCM>(cmd_url) : nullptr;
    std::vector<std::unique_ptr<lcm::LCM>> data;
    for (int k = 0; k < processes; ++k) data.push_back(on ? std::make_unique<lcm::LCM>(troupe::data_lane_url(url, k)) : nullptr);
    lcm::LCM& replies_in = on ? *command : control;
    Counter counter;
    replies_in.subscribe("R[0-9]+/CMD", &Counter::on_reply, &counter);
    std::vector<std::string> channels;
    for (int k = 0; k < processes; ++k) channels.push_back("R" + std::to_string(k) + "/DATA");
    std::vector<char> message(static_cast<std::size_t>(std::max(bytes, 8)));

    auto round = [&](std::int64_t r) {
        counter.last = r;
        counter.replies = 0;
        std::memcpy(message.data(), &r, sizeof r);
        for (int k = 0; k < processes; ++k)
            (on ? *data[static_cast<std::size_t>(k)] : control).publish(channels[static_cast<std::size_t>(k)], message.data(), static_cast<unsigned>(message.size()));
        const auto give_up = Clock::now() + std::chrono::milliseconds(200);
        while (counter.replies < processes && Clock::now() < give_up) replies_in.handleTimeout(50);
        return counter.replies == processes;
    };
    // Warm up until every process answers (they subscribe after the fork).
    std::int64_t r = 0;
    while (!round(r++)) {}
    int lost = 0;
    const auto t0 = Clock::now();
    for (int i = 0; i < rounds; ++i) lost += round(r++) ? 0 : 1;
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();

    std::int64_t quit = -1;
    std::memcpy(message.data(), &quit, sizeof quit);
    for (int k = 0; k < processes; ++k)
        for (int n = 0; n < 3; ++n)
            (on ? *data[static_cast<std::size_t>(k)] : control).publish(channels[static_cast<std::size_t>(k)], message.data(), static_cast<unsigned>(message.size()));
    for (pid_t pid : children) {
        int status = 0;
        for (int n = 0; n < 50 && waitpid(pid, &status, WNOHANG) == 0; ++n) usleep(20000);
        kill(pid, SIGKILL);
        waitpid(pid, &status, WNOHANG);
    }
    const std::string key = "lcm_floor_" + std::string(on ? "lanes" : "onegroup") + "_" + std::to_string(processes) + "p";
    std::printf("%s_rounds_per_s: %.0f\n", key.c_str(), rounds / wall);
    std::printf("%s_lost_rounds: %d\n", key.c_str(), lost);
    return 0;
}
