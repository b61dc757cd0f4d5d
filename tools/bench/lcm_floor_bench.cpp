// troupe-bench-lcm-floor: the fastest lock-step round LCM allows here, with no
// simulation and no controller: one message of the size of a robot's readings
// to each robot process, one short reply from each, repeated. It is the floor
// the lock-step figures of docs/PERFORMANCE.md are measured against.
//
//   --lanes on:  each process hears its messages on its own port (a data lane),
//                replies go to one port only the "server" hears (the command lane)
//   --lanes off: every message on the one URL (every process hears everything)
//   --lanes direct: as on, with every lane read in the handling thread
//                (troupe::LaneReceiver, as troupe-server and troupe-robot read
//                theirs) instead of through LCM's receive thread
//   --spin-us N: the "server" waits for the replies N µs without sleeping
//                before it sleeps, as troupe-server --spin-us does (keys *_spin_*)
#include "cli_parse.hpp"
#include "duration_histogram.hpp"
#include "lane_receiver.hpp"
#include "lcm_lanes.hpp"
#include "main_guard.hpp"

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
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

// Where a process hears its messages: an LCM instance, or a lane read directly.
class Inbox {
public:
    Inbox(lcm::LCM& lcm, const std::string& direct_url) : lcm_(lcm) {
        if (!direct_url.empty()) lane_ = std::make_unique<troupe::LaneReceiver>(direct_url);
    }
    template <class H>
    void subscribe(const std::string& channel, void (H::*fn)(const lcm::ReceiveBuffer*, const std::string&), H* object) {
        if (lane_) lane_->subscribe(channel, fn, object);
        else lcm_.subscribe(channel, fn, object);
    }
    void wait(int timeout_ms) {
        if (!lane_) {
            lcm_.handleTimeout(timeout_ms);
            return;
        }
        pollfd fd{lane_->getFileno(), POLLIN, 0};
        if (::poll(&fd, 1, timeout_ms) > 0) lane_->handle();
    }

private:
    lcm::LCM& lcm_;
    std::unique_ptr<troupe::LaneReceiver> lane_;
};

int run_process(const std::string& base, const std::string& data_url, const std::string& cmd_url, int k, bool direct) {
    lcm::LCM control(base);
    // The data lane through LCM, unless there is none or it is read directly.
    const auto data = data_url.empty() || direct ? nullptr : std::make_unique<lcm::LCM>(data_url);
    lcm::LCM command(cmd_url.empty() ? base : cmd_url);
    Inbox in(data ? *data : control, direct ? data_url : "");
    Echo echo{cmd_url.empty() ? &control : &command, "R" + std::to_string(k) + "/CMD"};
    in.subscribe("R" + std::to_string(k) + "/DATA", &Echo::on_data, &echo);
    while (!echo.quit) in.wait(1000);
    return 0;
}

}  // namespace

// main's body; main below runs it inside run_main (common/main_guard.hpp).
static int program_main(int argc, char** argv) {
    CLI::App app{"troupe-bench-lcm-floor: LCM's lock-step round floor (one message out to each process, one reply back)"};
    int processes = 4, rounds = 20000, bytes = 900, spin_us = 0;
    std::string url = "udpm://239.255.76.67:7460?ttl=0", lanes = "on";
    app.add_option("--processes", processes, "Robot processes")->capture_default_str();
    app.add_option("--rounds", rounds, "Rounds")->capture_default_str();
    app.add_option("--bytes", bytes, "Bytes of each process's message")->capture_default_str();
    app.add_option("--lcm-url", url, "Base LCM URL")->capture_default_str();
    app.add_option("--lanes", lanes, "on: a data lane per process; off: one URL; direct: lanes read without LCM's receive thread")
        ->check(CLI::IsMember({"on", "off", "direct"}));
    app.add_option("--spin-us", spin_us, "Wait for a round's replies this long without sleeping, then sleep")
        ->capture_default_str()->check(CLI::Range(0, 100000));
    TROUPE_CLI_PARSE(app, argc, argv)
    const bool direct = lanes == "direct";
    const bool on = lanes != "off";
    const std::string cmd_url = on ? troupe::command_lane_url(url) : "";

    std::vector<pid_t> children;
    for (int k = 0; k < processes; ++k) {
        const pid_t pid = fork();
        if (pid == 0) _exit(run_process(url, on ? troupe::data_lane_url(url, k) : "", cmd_url, k, direct));
        children.push_back(pid);
    }
    lcm::LCM control(url);
    std::unique_ptr<lcm::LCM> command = on && !direct ? std::make_unique<lcm::LCM>(cmd_url) : nullptr;
    std::vector<std::unique_ptr<lcm::LCM>> data;
    for (int k = 0; k < processes; ++k) data.push_back(on ? std::make_unique<lcm::LCM>(troupe::data_lane_url(url, k)) : nullptr);
    Inbox replies_in(command ? *command : control, direct ? cmd_url : "");
    Counter counter;
    replies_in.subscribe("R[0-9]+/CMD", &Counter::on_reply, &counter);
    std::vector<std::string> channels;
    for (int k = 0; k < processes; ++k) channels.push_back("R" + std::to_string(k) + "/DATA");
    std::vector<char> message(static_cast<std::size_t>(std::max(bytes, 8)));

    // Where a round's time goes, as troupe-server --round-times has it for a lock-step round.
    troupe::DurationHistogram send_us, replies_us;
    auto round = [&](std::int64_t r) {
        counter.last = r;
        counter.replies = 0;
        std::memcpy(message.data(), &r, sizeof r);
        const auto began = Clock::now();
        for (int k = 0; k < processes; ++k)
            (on ? *data[static_cast<std::size_t>(k)] : control).publish(channels[static_cast<std::size_t>(k)], message.data(), static_cast<unsigned>(message.size()));
        const auto sent = Clock::now();
        const auto give_up = sent + std::chrono::milliseconds(200);
        const auto spin_until = sent + std::chrono::microseconds(spin_us);
        while (counter.replies < processes && Clock::now() < spin_until) replies_in.wait(0);
        while (counter.replies < processes && Clock::now() < give_up) replies_in.wait(50);
        send_us.add(sent - began);
        replies_us.add(Clock::now() - sent);
        return counter.replies == processes;
    };
    // Warm up until every process answers (they subscribe after the fork).
    std::int64_t r = 0;
    while (!round(r++)) {}
    send_us = {};
    replies_us = {};  // the rounds timed, not the warm-up's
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
    const std::string key = "lcm_floor_" + std::string(direct ? "direct" : on ? "lanes" : "onegroup") + (spin_us > 0 ? "_spin" : "") + "_" +
                            std::to_string(processes) + "p";
    std::printf("%s_rounds_per_s: %.0f\n", key.c_str(), rounds / wall);
    std::printf("%s_lost_rounds: %d\n", key.c_str(), lost);
    std::printf("%s_send_us_p50: %.1f\n", key.c_str(), send_us.percentile_us(0.5));
    std::printf("%s_replies_us_p50: %.1f\n", key.c_str(), replies_us.percentile_us(0.5));
    return 0;
}

int main(int argc, char** argv) {
    return troupe::run_main("troupe-bench-lcm-floor", [&] { return program_main(argc, argv); });
}
