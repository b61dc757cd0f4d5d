// troupe-test-flood: floods a trial's command lane with robot commands that
// must be refused, for the scenario tests that check a flood slows a trial
// but never changes its result.
//
// It writes LCM datagrams ("LC02", a sequence number, the channel, the
// payload) straight to a UDP socket, as fast as the kernel takes them: on
// each robot's <prefix>/<robot>/CMD channel in turn, a robot_cmd_t with a MAC
// of random bytes (padded, if asked, so that each costs the receiver more to
// check), or now and then random bytes that do not decode. It stops
// after --count datagrams or --seconds, whichever comes first, and prints how
// many it sent. Multicast ttl 0 and loopback on: nothing leaves the host (the
// tests run it in a network namespace of their own besides).
#include "cli_parse.hpp"
#include "lcm_lanes.hpp"

#include <troupe_lcm/robot_cmd_t.hpp>

#include <CLI/CLI.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

// One LCM short-message datagram: magic, sequence number, channel, NUL, payload.
std::vector<std::uint8_t> lcm_datagram(std::uint32_t sequence, const std::string& channel, const std::vector<std::uint8_t>& payload) {
    std::vector<std::uint8_t> d;
    const std::uint32_t words[2] = {htonl(0x4c433032u), htonl(sequence)};
    const auto* w = reinterpret_cast<const std::uint8_t*>(words);
    d.insert(d.end(), w, w + sizeof words);
    d.insert(d.end(), channel.begin(), channel.end());
    d.push_back(0);
    d.insert(d.end(), payload.begin(), payload.end());
    return d;
}

std::vector<std::uint8_t> forged_command(std::mt19937_64& rng, const std::string& robot, const std::string& behaviour) {
    troupe_lcm::robot_cmd_t cmd{};
    cmd.header.trial_id = static_cast<std::int64_t>(rng() >> 1);
    cmd.header.step = static_cast<std::int64_t>(rng() % 100000);
    cmd.header.robot = robot;
    cmd.position2d.vx_mps = 1.0;
    cmd.behaviour = behaviour;
    cmd.mac_size = 32;
    cmd.mac.resize(32);
    for (auto& b : cmd.mac) b = static_cast<std::uint8_t>(rng());
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(cmd.getEncodedSize()));
    cmd.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    return bytes;
}

std::vector<std::uint8_t> garbage(std::mt19937_64& rng) {
    std::vector<std::uint8_t> bytes(8 + rng() % 120);
    for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
    return bytes;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"troupe-test-flood: send robot commands that must be refused to a trial's command lane, as fast as possible"};
    std::string url, prefix = "TROUPE", robots_csv = "robot0,robot1,robot2,robot3";
    long count = 100000;
    double seconds = 5.0;
    std::uint64_t seed = 1;
    bool base = false;
    std::size_t padding = 0;
    app.add_option("--lcm-url", url, "The trial's base LCM URL (udpm)")->required();
    app.add_option("--channel-prefix", prefix, "Channel prefix")->capture_default_str();
    app.add_option("--robots", robots_csv, "Robot names whose CMD channels are flooded, comma-separated")->capture_default_str();
    app.add_option("--count", count, "Datagrams to send at most")->capture_default_str();
    app.add_option("--seconds", seconds, "Send for at most this long")->capture_default_str();
    app.add_option("--seed", seed, "Seed of the forged contents")->capture_default_str();
    app.add_option("--padding", padding, "Bytes of behaviour name in each forged command (more work for the receiver)")
        ->check(CLI::Range(0, 60000));
    app.add_flag("--base", base, "Flood the base URL instead of the command lane");
    TROUPE_CLI_PARSE(app, argc, argv)

    const auto lane = troupe::parse_udpm_url(base ? url : troupe::command_lane_url(url));
    if (!lane) {
        std::fprintf(stderr, "troupe-test-flood: '%s' is not a udpm URL\n", url.c_str());
        return 2;
    }
    std::vector<std::string> robots;
    std::stringstream csv(robots_csv);
    for (std::string n; std::getline(csv, n, ',');)
        if (!n.empty()) robots.push_back(n);
    if (robots.empty()) robots.push_back("robot0");

    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    const int ttl = 0, loop = 1;
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(lane->port));
    if (fd < 0 || ::inet_pton(AF_INET, lane->group.c_str(), &to.sin_addr) != 1 ||
        ::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl) < 0 ||
        ::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) < 0) {
        std::fprintf(stderr, "troupe-test-flood: cannot open a socket to %s: %s\n", lane->str().c_str(), std::strerror(errno));
        return 1;
    }

    std::mt19937_64 rng(seed);
    const std::string behaviour(padding, 'x');
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    long sent = 0;
    for (long k = 0; k < count; ++k) {
        if ((k & 255) == 0 && std::chrono::steady_clock::now() >= until) break;
        const std::string& robot = robots[static_cast<std::size_t>(k) % robots.size()];
        const auto payload = k % 8 == 7 ? garbage(rng) : forged_command(rng, robot, behaviour);
        const auto d = lcm_datagram(static_cast<std::uint32_t>(k), prefix + "/" + robot + "/CMD", payload);
        if (::sendto(fd, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) == static_cast<ssize_t>(d.size()))
            ++sent;
    }
    ::close(fd);
    std::printf("%ld\n", sent);
    return 0;
}
