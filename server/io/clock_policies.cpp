// The two clocks of clock_policies.hpp; neither takes a step itself (the
// StepLoop does), each only says when and deals with the robots that are late.
#include "clock_policies.hpp"

#include <algorithm>
#include <string>

namespace troupe {

namespace {
using Clock = ServerState::Clock;
// A lock-step round this long says RUNNING on STATUS (and again as often), so that robots waiting for
// the next step do not take the server for gone (their silence rule: 2 s in troupe-robot).
constexpr auto kLongRound = std::chrono::milliseconds(500);
}  // namespace

// ---- lock-step ---------------------------------------------------------------

bool LockStepClock::prepare_round(const std::atomic<bool>& stop) {
    net_.drain();  // late attaches, supervisor commands
    if (!waits_.keep_team(stop, true)) return false;
    s_.links.begin_round();
    round_begun_ = Clock::now();
    const int team = static_cast<int>(s_.links.size());
    for (int i = 0; i < team; ++i)
        if (s_.links[i].attached) {
            const RetransmitTimer& timer = timer_of(i);
            Resends& r = resends_[static_cast<std::size_t>(i)];
            r.copies = 0;
            r.awaited = true;
            r.due = round_begun_ + timer.timeout();
        } else if (static_cast<std::size_t>(i) < resends_.size()) {
            resends_[static_cast<std::size_t>(i)].awaited = false;
        }
    return true;
}

RetransmitTimer& LockStepClock::timer_of(int i) {
    const RetransmitTimer fresh(std::chrono::milliseconds(s_.opt.resend_ms), std::chrono::microseconds(s_.opt.resend_min_us));
    if (resends_.size() < s_.links.size()) resends_.resize(s_.links.size(), Resends{fresh});
    Resends& r = resends_[static_cast<std::size_t>(i)];
    if (r.nonce != s_.links[i].client_nonce) {
        r.timer = fresh;
        r.nonce = s_.links[i].client_nonce;
    }
    return r.timer;
}

Clock::time_point LockStepClock::resend_due_readings(Clock::time_point now) {
    // UDP may lose a datagram either way; a robot that has answered this step repeats its command on a repeat.
    auto next = Clock::time_point::max();
    const int team = static_cast<int>(s_.links.size());
    for (int i = 0; i < team; ++i) {
        const RobotLinks::Link& link = s_.links[i];
        // A robot that attached during the round owes nothing for it (it is counted as answered).
        if (!link.attached || link.answered || static_cast<std::size_t>(i) >= resends_.size()) continue;
        Resends& r = resends_[static_cast<std::size_t>(i)];
        if (now >= r.due) {
            ++s_.counters.resent;
            loop_.publish_data(i);
            ++r.copies;
            r.due = now + r.timer.timeout(r.copies);
        }
        next = std::min(next, r.due);
    }
    return next;
}

void LockStepClock::sample_round_trips() {
    const int team = static_cast<int>(s_.links.size());
    for (int i = 0; i < team && static_cast<std::size_t>(i) < resends_.size(); ++i) {
        const RobotLinks::Link& link = s_.links[i];
        if (!link.attached || !link.answered) continue;
        // Only an answer to readings sent once, from the attachment the round began with.
        Resends& r = resends_[static_cast<std::size_t>(i)];
        if (!r.awaited || r.nonce != link.client_nonce) continue;
        r.timer.round_done(std::chrono::duration_cast<std::chrono::microseconds>(link.last_command - round_begun_), r.copies);
    }
}

bool LockStepClock::await_round(const std::atomic<bool>& stop) {
    auto deadline = Clock::now() + std::chrono::milliseconds(s_.opt.deadline_ms);
    auto status_at = Clock::now() + kLongRound;
    auto resend_at = Clock::time_point::max();
    for (std::size_t i = 0; i < resends_.size() && i < s_.links.size(); ++i)
        if (resends_[i].awaited) resend_at = std::min(resend_at, resends_[i].due);
    std::int64_t drops = net_.command_lane_drops();
    // --spin-us: the first part of the wait polls without sleeping, so that the server's own sleep and
    // wake-up are not on the round (docs/PERFORMANCE.md, "Spinning for the commands"). Only while every
    // robot's commands come on a lane this thread reads: through LCM's receive thread, which wants a core
    // too, spinning measured slower.
    const auto spin_until = Clock::now() + std::chrono::microseconds(every_command_on_a_lane() ? s_.opt.spin_us : 0);
    while (!stop && !s_.trial.finished() && s_.links.awaiting() > 0) {
        auto now = Clock::now();
        if (now >= deadline) {
            // The kernel dropped commands on the lane meanwhile (a flood): a missing answer may have
            // been among them, so the deadline runs again. Only a deadline without loss detaches, at
            // this very step, as it would have without the flood.
            if (net_.command_lane_drops() == drops) break;
            drops = net_.command_lane_drops();
            deadline = now + std::chrono::milliseconds(s_.opt.deadline_ms);
        }
        if (now >= status_at) {
            // A long round (a slow robot, a flood): the robots that have answered hear the server still.
            feed_.publish_status(s_.trial);
            status_at = now + kLongRound;
        }
        if (now >= resend_at) resend_at = resend_due_readings(now);
        const auto wake = std::min({deadline, resend_at, status_at});
        net_.handle(now < spin_until ? std::chrono::microseconds(0)
                                     : std::max(std::chrono::microseconds(1),
                                                std::chrono::duration_cast<std::chrono::microseconds>(wake - Clock::now())));
    }
    if (stop || s_.trial.finished()) return false;
    sample_round_trips();
    detach_the_silent();
    return true;
}

bool LockStepClock::every_command_on_a_lane() const {
    if (s_.opt.spin_us == 0) return false;
    for (int i = 0; i < static_cast<int>(s_.links.size()); ++i)
        if (s_.links[i].attached && s_.links[i].lane < 0) return false;
    return true;
}

void LockStepClock::detach_the_silent() {
    RobotLinks& links = s_.links;
    const int team = static_cast<int>(links.size());
    for (int i = 0; links.awaiting() > 0 && i < team; ++i)
        if (links[i].attached && !links[i].answered) {
            ++s_.counters.detaches_deadline;
            std::string why = "no command for step " + std::to_string(s_.sim.step_index()) + " within " +
                              std::to_string(s_.opt.deadline_ms) + " ms";
            if (links[i].refused_in_round > 0)
                why += "; " + std::to_string(links[i].refused_in_round) + " of its commands were refused, the last because " +
                       links[i].last_refusal;
            admission_.detach(i, why, true);
        }
}

// Lock-step for watching: no faster than pace x real time (still every command, still deterministic).
void LockStepClock::after_step(const std::atomic<bool>& stop) {
    if (s_.opt.pace <= 0.0) return;
    const auto period = std::chrono::duration<double>(s_.sim.world().time_step_s / s_.opt.pace);
    if (paced_from_ == Clock::time_point{} || s_.paused) paced_from_ = Clock::now(), paced_steps_ = 0;
    ++paced_steps_;
    const auto due = paced_from_ + std::chrono::duration_cast<Clock::duration>(period * static_cast<double>(paced_steps_));
    while (!stop && Clock::now() < due) net_.handle(std::max(1, ms_until(due)));
}

// ---- real time ---------------------------------------------------------------

RealTimeClock::RealTimeClock(ServerState& state, ServerTransport& transport, TeamWaits& waits)
    : s_(state), net_(transport), waits_(waits),
      period_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(state.sim.world().time_step_s / std::max(1e-6, state.opt.speedup)))) {}

// The watchdog counts from the start, not from a robot's attach during the wait.
void RealTimeClock::before_start() {
    for (int i = 0; i < static_cast<int>(s_.links.size()); ++i)
        if (s_.links[i].attached) s_.links[i].last_command = Clock::now();
}

bool RealTimeClock::prepare_round(const std::atomic<bool>& stop) {
    if (waits_.team_gone()) {
        if (!waits_.keep_team(stop, true)) return false;
        next_ = Clock::now();  // the wait is not time to catch up on
    }
    return true;
}

bool RealTimeClock::await_round(const std::atomic<bool>& stop) {
    next_ += period_;
    if (s_.paused) next_ = Clock::now() + period_;  // single steps do not race to catch up
    while (!stop && !s_.trial.finished() && Clock::now() < next_) net_.handle(std::max(1, ms_until(next_)));
    if (stop || s_.trial.finished()) return false;
    const auto now = Clock::now();
    for (int i = 0; i < static_cast<int>(s_.links.size()); ++i) {
        RobotLinks::Link& link = s_.links[i];
        if (link.attached && now - link.last_command > std::chrono::milliseconds(s_.opt.watchdog_ms)) {
            // Stale command: stop the motors but keep the robot attached.
            s_.trial.set_command(i, RobotCommand{});
            if (link.last_command != Clock::time_point{}) ++s_.counters.watchdog_stops;
            link.last_command = Clock::time_point{};
        }
    }
    return true;
}

}  // namespace troupe
