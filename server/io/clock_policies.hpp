// The server's two clocks (docs/PROTOCOL.md, "Lock-step" and "Real time"), as
// policies of the one StepLoop.
//   LockStepClock: a round lasts until every attached robot has answered with
//   its command for the step; one that has not by its deadline is detached (a
//   deadline that saw the kernel drop commands runs again), readings are
//   re-sent to the silent ones, and a long round says RUNNING on STATUS.
//   With --pace, no faster than pace x real time. Deterministic.
//   RealTimeClock: a round lasts one period of wall time (time step / speedup),
//   with each robot's latest command; one older than the watchdog stops it.
#pragma once

#include "step_loop.hpp"
#include "trial_feed.hpp"

namespace troupe {

class LockStepClock final : public ClockPolicy {
public:
    LockStepClock(ServerState& state, ServerTransport& transport, TeamWaits& waits, RobotAdmission& admission,
                  StepLoop& loop, TrialFeed& feed)
        : s_(state), net_(transport), waits_(waits), admission_(admission), loop_(loop), feed_(feed) {}

    bool prepare_round(const std::atomic<bool>& stop) override;
    bool await_round(const std::atomic<bool>& stop) override;
    void after_step(const std::atomic<bool>& stop) override;

private:
    void detach_the_silent();

    ServerState& s_;
    ServerTransport& net_;
    TeamWaits& waits_;
    RobotAdmission& admission_;
    StepLoop& loop_;
    TrialFeed& feed_;
    ServerState::Clock::time_point paced_from_{};  // with a pace: when the current run of paced steps began
    std::int64_t paced_steps_ = 0;
};

class RealTimeClock final : public ClockPolicy {
public:
    RealTimeClock(ServerState& state, ServerTransport& transport, TeamWaits& waits);

    void before_start() override;
    void stepping_begins() override { next_ = s_.stepping_started; }
    bool prepare_round(const std::atomic<bool>& stop) override;
    bool await_round(const std::atomic<bool>& stop) override;

private:
    ServerState& s_;
    ServerTransport& net_;
    TeamWaits& waits_;
    ServerState::Clock::duration period_;
    ServerState::Clock::time_point next_{};
};

}  // namespace troupe
