// A recording of an in-process trial: an LCM event log (lcm-logger's format)
// with the channels, messages and order of a trial recorded over LCM
// (GEOMETRY at the start and every 1000 steps; WORLD every step; STATUS every
// 50 steps and at the end; each robot's DATA, CMD and STATE every step),
// stamped with simulated time, so that troupe-view --replay, troupe-view
// render and lcm-logplayer (at simulated pace) take it as they take the other.
#pragma once

#include "controller.hpp"
#include "event_log.hpp"
#include "lcm_codec.hpp"
#include "trial.hpp"

#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/robot_data_t.hpp>

#include <string>
#include <vector>

namespace troupe {

class TrialRecorder final : public TrialHook {
public:
    // Throws std::runtime_error when path cannot be written.
    TrialRecorder(const std::string& path, std::string channel_prefix, std::int64_t trial_id);

    void pre_step(Trial& trial) override;
    void finished(Trial& trial) override;
    // One robot's step: the readings it got, the command it sent, why.
    void robot_step(const Trial& trial, int robot, const troupe_lcm::robot_data_t& data, const troupe_lcm::robot_cmd_t& cmd,
                    const client::Controller& controller);

    std::int64_t trial_id() const { return trial_id_; }

private:
    template <class Msg>
    void write(const std::string& channel, const Msg& msg, double sim_time_s) {
        log_.write(channel, msg, static_cast<std::int64_t>(sim_time_s * 1e6 + 0.5));
    }
    void write_world(const Trial& trial);

    EventLogWriter log_;
    std::string prefix_;
    std::int64_t trial_id_;
    SnapshotEncoder snapshots_;
    std::vector<std::uint8_t> attached_;
    std::int64_t last_world_step_ = -1;
};

}  // namespace troupe
