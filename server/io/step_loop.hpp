// The server's trial from its start to the end of its last step, whatever its
// clock: wait for the team, start the trial, act on its events, then round after
// round hand out the readings and let the clock policy decide when the step is
// taken (every answer in lock-step, wall time in real time). Each step ends the
// same way for both: the trial steps (its hooks run: the feed's schedule, the
// record), the round closes, a single step asked for while paused is used up,
// and the next step's events are acted on.
#pragma once

#include "event_actions.hpp"
#include "readings_bundles.hpp"
#include "server_state.hpp"
#include "server_transport.hpp"
#include "team_waits.hpp"

#include "duration_histogram.hpp"

#include <troupe_lcm/robot_data_t.hpp>

#include <atomic>

namespace troupe {

// When a round's step is taken, and what is done to the robots meanwhile.
class ClockPolicy {
public:
    virtual ~ClockPolicy() = default;
    // After the wait for the team, before the trial starts.
    virtual void before_start() {}
    // The trial has started (its first readings are final): stepping begins now.
    virtual void stepping_begins() {}
    // Before a round's readings go out; false: the trial cannot go on (no team).
    virtual bool prepare_round(const std::atomic<bool>& stop) = 0;
    // The round, its readings out; true when the step is to be taken, false when stopped or ended meanwhile.
    virtual bool await_round(const std::atomic<bool>& stop) = 0;
    // After the step and its events.
    virtual void after_step(const std::atomic<bool>&) {}
};

// Where the rounds' wall time went, kept when troupe-server is given --round-times: the
// clock's preparing (lock-step: what came in between rounds, a late attach, a supervisor
// command), the readings made and sent, the clock's wait (lock-step: until the last
// robot's command), the step, and the whole round from one round's readings to the next one's.
struct RoundTimes {
    DurationHistogram prepare, readings_out, await, step, round;
};

class StepLoop {
public:
    StepLoop(ServerState& state, ServerTransport& transport, TeamWaits& waits, EventActions& events)
        : s_(state), net_(transport), waits_(waits), events_(events), bundles_(transport, state.channels.data_bundle()) {}

    void run(ClockPolicy& clock, const std::atomic<bool>& stop);
    // Robot i's readings of the current step, on its data lane when it has one.
    void publish_data(int i);
    // Every attached robot's readings of the current step: bundled on its data lane for the
    // robots that asked for bundles (readings_bundles.hpp), one message each for the rest.
    void publish_round();
    const RoundTimes& round_times() const { return times_; }

private:
    ServerState& s_;
    ServerTransport& net_;
    TeamWaits& waits_;
    EventActions& events_;
    void fill_data(int i, troupe_lcm::robot_data_t& msg) const;

    troupe_lcm::robot_data_t data_msg_{};
    ReadingsBundles bundles_;
    RoundTimes times_;
};

}  // namespace troupe
