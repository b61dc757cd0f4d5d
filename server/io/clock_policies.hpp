// The server's two clocks (docs/PROTOCOL.md, "Lock-step" and "Real time"), as
// policies of the one StepLoop.
//   LockStepClock: a round lasts until every attached robot has answered with
//   its command for the step; one that has not by its deadline is detached (a
//   deadline that saw the kernel drop commands runs again), readings are
//   re-sent to the silent ones when each one's retransmission timeout is over
//   (retransmit_timer.hpp: from its measured answer times, doubled for each
//   copy, --resend-min-ms to --resend-ms), and a long round says RUNNING on STATUS.
//   With --pace, no faster than pace x real time. Deterministic.
//   RealTimeClock: a round lasts one period of wall time (time step / speedup),
//   with each robot's latest command; one older than the watchdog stops it.
#pragma once

#include "retransmit_timer.hpp"
#include "step_loop.hpp"
#include "trial_feed.hpp"

#include <vector>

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
    // Every attached robot's commands come on a lane (read in this thread), none through LCM's receive thread.
    bool every_command_on_a_lane() const;
    // A robot's timer, made afresh for each of its attachments (a new process may be nearer or farther).
    RetransmitTimer& timer_of(int i);
    // Readings again to each robot still silent whose timeout is over; the next time one is due.
    ServerState::Clock::time_point resend_due_readings(ServerState::Clock::time_point now);
    // At a round's end: the answer times of the robots whose readings went out once.
    void sample_round_trips();

    struct Resends {
        RetransmitTimer timer;
        std::int64_t nonce = 0;  // the attachment it times
        bool awaited = false;    // attached when the round began: it owes the round's command
        int copies = 0;          // readings sent again this round
        ServerState::Clock::time_point due{};
    };

    ServerState& s_;
    ServerTransport& net_;
    TeamWaits& waits_;
    RobotAdmission& admission_;
    StepLoop& loop_;
    TrialFeed& feed_;
    ServerState::Clock::time_point paced_from_{};  // with a pace: when the current run of paced steps began
    std::int64_t paced_steps_ = 0;
    std::vector<Resends> resends_;                 // by robot index
    ServerState::Clock::time_point round_begun_{};  // when the round's readings started to go out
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
