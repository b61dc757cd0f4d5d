// troupe-bench-round (Google Benchmark): the server's own work in one
// lock-step round, without physics and without sockets: every robot's readings
// encoded as the wire carries them, and every robot's command decoded, matched
// to its robot and applied, with the countdown of robots still to answer.
// LinearLookup is the same round as the server did it before (a name search
// with a channel name built per command, a scan of every robot after each):
// its cost per robot grows with the team, the table's does not.
// CommandMac is what a trial secret adds per command: the robot's signature and
// the server's check (docs/PROTOCOL.md, "Authentication"); DataMac what it adds
// per robot's readings: the server's MAC after the message and the robot's check
// (docs/PROTOCOL.md, "Signed server messages").
#include "bench_worlds.hpp"
#include "channels.hpp"
#include "lcm_codec.hpp"
#include "main_guard.hpp"
#include "message_auth.hpp"
#include "receive.hpp"
#include "robot_links.hpp"
#include "trial.hpp"

#include <benchmark/benchmark.h>
#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/robot_data_t.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace {

struct Round {
    troupe::Trial trial;
    std::vector<std::string> cmd_channels;
    std::vector<std::vector<std::uint8_t>> cmds;  // each robot's command as it arrives
    troupe_lcm::robot_data_t data{};
    std::vector<std::uint8_t> out;
    troupe::Channels channels;

    explicit Round(int robots) : trial(troupe::bench::scale_world(robots), 1) {
        trial.start();
        for (int i = 0; i < robots; ++i) {
            const std::string& name = trial.sim().world().robots[static_cast<std::size_t>(i)].name;
            cmd_channels.push_back(channels.command(name));
            troupe_lcm::robot_cmd_t c{};
            c.header = {42, 0, name};
            c.position2d.vx_mps = 0.2;
            c.behaviour = "random_walk";
            std::vector<std::uint8_t> buf(static_cast<std::size_t>(c.getEncodedSize()));
            c.encode(buf.data(), 0, static_cast<int>(buf.size()));
            cmds.push_back(std::move(buf));
        }
    }

    // The readings of robot i, encoded (what publish does before the socket).
    void encode_data(int i) {
        const troupe::Simulation& sim = trial.sim();
        data.header = {42, sim.step_index(), sim.world().robots[static_cast<std::size_t>(i)].name};
        data.sim_time_s = sim.sim_time_s();
        troupe::encode_readings(sim.readings(i), data);
        out.resize(static_cast<std::size_t>(data.getEncodedSize()));
        data.encode(out.data(), 0, static_cast<int>(out.size()));
        benchmark::DoNotOptimize(out.data());
    }
};

void LockStepRound(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    Round r(n);
    troupe::RobotLinks links{troupe::Channels()};
    const auto now = troupe::RobotLinks::Clock::now();
    for (int i = 0; i < n; ++i) {
        links.add(r.trial.sim().world().robots[static_cast<std::size_t>(i)].name);
        links.attach(i, i + 1, i % 16, now);
    }
    for (auto _ : state) {
        links.begin_round();
        for (int i = 0; i < n; ++i) r.encode_data(i);
        for (int i = 0; i < n && links.awaiting() > 0; ++i) {
            troupe_lcm::robot_cmd_t cmd{};
            if (!troupe::decode_message(r.cmds[static_cast<std::size_t>(i)].data(), r.cmds[static_cast<std::size_t>(i)].size(), cmd)) continue;
            const int k = links.index_of_command_channel(r.cmd_channels[static_cast<std::size_t>(i)]);
            if (k < 0 || cmd.header.robot != r.trial.sim().world().robots[static_cast<std::size_t>(k)].name || links[k].answered) continue;
            r.trial.set_command(k, troupe::decode_command(cmd), cmd.behaviour);
            links.answer(k, 0, now);
        }
        benchmark::DoNotOptimize(links.awaiting());
    }
    state.SetItemsProcessed(state.iterations() * n);
}

void LinearLookup(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    Round r(n);
    std::vector<char> answered(static_cast<std::size_t>(n), 0);
    for (auto _ : state) {
        std::fill(answered.begin(), answered.end(), 0);
        for (int i = 0; i < n; ++i) r.encode_data(i);
        for (int i = 0; i < n; ++i) {
            troupe_lcm::robot_cmd_t cmd{};
            if (!troupe::decode_message(r.cmds[static_cast<std::size_t>(i)].data(), r.cmds[static_cast<std::size_t>(i)].size(), cmd)) continue;
            const int k = r.trial.sim().robot_index(cmd.header.robot);
            if (k < 0 || r.cmd_channels[static_cast<std::size_t>(i)] != r.channels.command(cmd.header.robot)) continue;
            r.trial.set_command(k, troupe::decode_command(cmd), cmd.behaviour);
            answered[static_cast<std::size_t>(k)] = 1;
            benchmark::DoNotOptimize(std::all_of(answered.begin(), answered.end(), [](char a) { return a != 0; }));
        }
    }
    state.SetItemsProcessed(state.iterations() * n);
}

}  // namespace

void CommandMac(benchmark::State& state) {
    const troupe::TrialSecret secret = troupe::TrialSecret::from_text("0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef");
    troupe_lcm::robot_cmd_t cmd{};
    cmd.header = {42, 7, "robot12"};
    cmd.position2d.vx_mps = 0.3;
    cmd.behaviour = "random_walk";
    for (auto _ : state) {
        secret.sign(cmd);
        benchmark::DoNotOptimize(secret.verify(cmd));
        ++cmd.header.step;
    }
}

// Arg 0: the same encode and decode without a secret, what the MAC is added to.
void DataMac(benchmark::State& state) {
    const troupe::TrialSecret secret = state.range(0) == 0 ? troupe::TrialSecret{}
        : troupe::TrialSecret::from_text("0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef");
    Round r(4);
    r.encode_data(0);
    std::vector<std::uint8_t> payload;
    troupe_lcm::robot_data_t heard{};
    for (auto _ : state) {
        secret.with_mac(r.data, payload);
        benchmark::DoNotOptimize(secret.take_signed(payload.data(), payload.size(), heard));
        ++r.data.header.step;
    }
    state.counters["bytes"] = static_cast<double>(payload.size());
}

BENCHMARK(CommandMac)->Unit(benchmark::kMicrosecond);
BENCHMARK(DataMac)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(LockStepRound)->Arg(4)->Arg(64)->Arg(1024)->Unit(benchmark::kMicrosecond);
BENCHMARK(LinearLookup)->Arg(4)->Arg(64)->Arg(1024)->Unit(benchmark::kMicrosecond);
// BENCHMARK_MAIN's work, inside run_main: an exception ends it with a message.
int main(int argc, char** argv) {
    return troupe::run_main("troupe-bench-round", [&] {
        benchmark::Initialize(&argc, argv);
        if (benchmark::ReportUnrecognizedArguments(argc, argv)) return troupe::kExitUsage;
        benchmark::RunSpecifiedBenchmarks();
        benchmark::Shutdown();
        return troupe::kExitOk;
    });
}
