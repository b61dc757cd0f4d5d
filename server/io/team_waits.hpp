// The server's waits for its robots: for the whole team at the start, for one
// that joins or recovers (lock-step), for any when the team is gone, and while
// paused. Each handles traffic as it waits and says so on STATUS (WAITING at
// 5 Hz, PAUSED at 2 Hz), and gives up after --start-wait-ms: a trial whose
// team is gone and does not come back ends as no_robots, never simulated on to
// its time limit.
#pragma once

#include "server_state.hpp"
#include "server_transport.hpp"
#include "trial_feed.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>

namespace troupe {

// Whole milliseconds until t, rounded up (0 when past).
inline int ms_until(std::chrono::steady_clock::time_point t) {
    const auto us = std::chrono::duration_cast<std::chrono::microseconds>(t - std::chrono::steady_clock::now()).count();
    return us <= 0 ? 0 : static_cast<int>((us + 999) / 1000);
}

class TeamWaits {
public:
    TeamWaits(ServerState& state, ServerTransport& transport, TrialFeed& feed) : s_(state), net_(transport), feed_(feed) {}

    // Up to --start-wait-ms for every robot of the world to attach.
    void wait_for_robots(const std::atomic<bool>& stop);
    // The same for one robot that joined, or that recovers from a kill: in lock-step it
    // takes part from the step it entered at, so the trial stays the same.
    void wait_for_robot(int i, const std::atomic<bool>& stop);
    // No robot attached, and one missing that no scripted kill took away.
    bool team_gone() const;
    // Whether the trial has robots to go on with: when the team is gone the server waits for one to
    // attach (wait: not again right after the start's own wait); when none comes the trial ends as NoRobots.
    bool keep_team(const std::atomic<bool>& stop, bool wait);
    // While paused with no single steps asked for; false when stopped (or ended) meanwhile.
    bool wait_while_paused(const std::atomic<bool>& stop);

private:
    // Handles traffic, saying WAITING on STATUS, until arrived() or --start-wait-ms is over; returns arrived().
    template <class Arrived>
    bool wait_until(const std::atomic<bool>& stop, Arrived arrived) {
        using Clock = ServerState::Clock;
        const auto give_up = Clock::now() + std::chrono::milliseconds(s_.opt.start_wait_ms);
        auto next_status = Clock::now();
        while (!stop && !s_.trial.finished() && !arrived() && Clock::now() < give_up) {
            if (Clock::now() >= next_status) {
                feed_.publish_status(s_.trial, troupe_lcm::trial_status_t::WAITING);
                next_status = Clock::now() + std::chrono::milliseconds(200);
            }
            net_.handle(std::max(1, std::min(50, ms_until(give_up))));
        }
        return arrived();
    }

    ServerState& s_;
    ServerTransport& net_;
    TrialFeed& feed_;
};

}  // namespace troupe
