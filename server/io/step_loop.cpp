// The one loop of both clocks: what differs between lock-step and real time
// is in clock_policies, what is the same (start, readings out, step, events) here.
#include "step_loop.hpp"

#include "lcm_codec.hpp"

namespace troupe {

void StepLoop::fill_data(int i, troupe_lcm::robot_data_t& msg) const {
    const Simulation& sim = s_.sim;
    msg.header.trial_id = s_.trial_id;
    msg.header.step = sim.step_index();
    msg.header.robot = s_.robot_name(i);
    msg.sim_time_s = sim.sim_time_s();
    encode_readings(sim.readings(i), msg);
}

void StepLoop::publish_data(int i) {
    fill_data(i, data_msg_);
    const std::string& chan = s_.links[i].data_channel;
    net_.publish(chan, data_msg_, &net_.data_lcm(s_.links[i].lane));
    net_.mirror_sent(chan, data_msg_);
}

void StepLoop::publish_round() {
    bundles_.begin(s_.trial_id, s_.sim.step_index());
    for (int i = 0; i < static_cast<int>(s_.links.size()); ++i) {
        const RobotLinks::Link& link = s_.links[i];
        if (!link.attached) continue;
        // A repeat of the attach request may have moved the robot off its lane: bundles need one.
        if (!link.bundled || link.lane < 0) {
            publish_data(i);
            continue;
        }
        fill_data(i, bundles_.next(link.lane));
        bundles_.add(link.lane, link.data_channel);
    }
    bundles_.flush();
}

void StepLoop::run(ClockPolicy& clock, const std::atomic<bool>& stop) {
    // The trial starts when every robot is there (or the start wait is over).
    waits_.wait_for_robots(stop);
    clock.before_start();
    s_.trial.start();
    events_.act(stop);
    s_.stepping_started = ServerState::Clock::now();
    clock.stepping_begins();
    if (!waits_.keep_team(stop, false)) return;
    using Clock = ServerState::Clock;
    const bool timed = s_.opt.round_times;
    Clock::time_point round_began{};
    while (!stop && !s_.trial.finished()) {
        if (!waits_.wait_while_paused(stop)) break;
        const Clock::time_point preparing = timed ? Clock::now() : Clock::time_point{};
        if (!clock.prepare_round(stop)) break;
        const Clock::time_point began = timed ? Clock::now() : Clock::time_point{};
        publish_round();
        const Clock::time_point out = timed ? Clock::now() : Clock::time_point{};
        s_.round_open = true;
        if (!clock.await_round(stop)) break;  // END_TRIAL ends the round too
        const Clock::time_point answered = timed ? Clock::now() : Clock::time_point{};
        s_.trial.step();
        if (timed) {
            times_.prepare.add(began - preparing);
            times_.readings_out.add(out - began);
            times_.await.add(answered - out);
            times_.step.add(Clock::now() - answered);
            if (round_began != Clock::time_point{}) times_.round.add(began - round_began);
            round_began = began;
        }
        s_.round_open = false;
        if (s_.step_budget > 0) --s_.step_budget;
        events_.act(stop);
        clock.after_step(stop);
    }
}

}  // namespace troupe
