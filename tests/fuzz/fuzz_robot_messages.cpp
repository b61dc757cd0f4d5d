// libFuzzer: every message troupe-robot accepts, decoded and handled as the
// robot handles it: an attach reply's home region, a readings message turned
// into the controller's readings and decided on by each algorithm, a detach,
// a status; a status and a readings message as a robot with a secret takes
// them (the MAC after the message); a bundle of readings, each robot's in it
// handled as a readings message, unsigned and signed. The first byte picks the type.
#include "controller.hpp"
#include "lcm_lanes.hpp"
#include "message_auth.hpp"
#include "receive.hpp"

#include <troupe_lcm/attach_reply_t.hpp>
#include <troupe_lcm/detach_t.hpp>
#include <troupe_lcm/readings_bundle_t.hpp>
#include <troupe_lcm/robot_data_t.hpp>
#include <troupe_lcm/trial_status_t.hpp>

#include <cstddef>
#include <cstdint>

using namespace troupe::client;

namespace {

// A robot's readings as its controller takes them, under each algorithm.
void decide_on(const troupe_lcm::robot_data_t& m, int steps) {
    const Readings r = readings_from(m);
    for (const std::string& algorithm : algorithm_names()) {
        ControllerParams p;
        Controller c("robot0", make_algorithm(algorithm, p), p, {0.0, 1.0, 0.0, 8.0}, 1);
        for (int k = 0; k < steps; ++k) (void)c.step(r);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    // A status, readings or a bundle as a robot with a secret takes them: the message, then exactly a MAC's bytes after it.
    static const troupe::TrialSecret secret = troupe::TrialSecret::from_text("a secret for fuzzing, 32 bytes..");
    const std::uint8_t* body = data + 1;
    const std::size_t n = size - 1;
    switch (data[0] % 5) {
        case 0: {
            troupe_lcm::attach_reply_t m{};
            if (!troupe::decode_message(body, n, m)) break;
            const HomeRegion home{m.home_x_min_m, m.home_x_max_m, m.home_y_min_m, m.home_y_max_m};
            (void)home.contains(m.home_x_min_m, m.home_y_max_m);
            (void)(m.command_url == troupe::command_lane_url("udpm://239.255.76.67:7667?ttl=0"));
            (void)troupe::parse_udpm_url(m.data_url);
            break;
        }
        case 1: {
            troupe_lcm::robot_data_t m{};
            if (!troupe::decode_message(body, n, m)) break;
            decide_on(m, 40);  // long enough for every multi-step behaviour
            break;
        }
        case 2: {
            troupe_lcm::detach_t m{};
            (void)troupe::decode_message(body, n, m);
            break;
        }
        case 3: {
            troupe_lcm::trial_status_t m{};
            (void)troupe::decode_message(body, n, m);
            troupe_lcm::trial_status_t signed_status{};
            (void)secret.take_signed(body, n, signed_status);
            troupe_lcm::robot_data_t signed_data{};
            (void)secret.take_signed(body, n, signed_data);
            break;
        }
        case 4: {
            // As client/bundle_reader.cpp takes a bundle (with a secret, a MAC after it; without, anything after it passed
            // over): each robot's readings in it, as far as the count and the array agree.
            troupe_lcm::readings_bundle_t m{};
            if (secret.take_signed(body, n, m) == troupe::TrialSecret::Heard::Garbled) break;
            const auto count = static_cast<std::size_t>(m.robots_count);
            for (std::size_t k = 0; k < count && k < m.robots.size() && k < 4; ++k) decide_on(m.robots[k], 10);
            break;
        }
    }
    return 0;
}
