// troupe-view --replay LOG: a recorded trial played back into the Scene on
// a clock the page controls (play, pause, seek to a step, speed as simulated
// seconds per wall second).
#pragma once

#include "log_index.hpp"
#include "page_messages.hpp"
#include "web_server.hpp"

#include <atomic>
#include <mutex>

namespace troupe::view {

class ReplaySource final : public Controls {
public:
    ReplaySource(LogIndex& log, Scene& scene, std::mutex& scene_mutex, double speed);

    // Advances the clock and loads the step it reaches, until stop is set.
    void run(const std::atomic<bool>& stop);

    std::string command(const nlohmann::json& cmd) override;
    nlohmann::json frame_extra() const override;

private:
    void show(std::size_t index);               // under clock_mutex_
    std::string apply(const ReplayCommand& c);  // under clock_mutex_

    LogIndex& log_;
    Scene& scene_;
    std::mutex& scene_mutex_;
    mutable std::mutex clock_mutex_;
    bool playing_ = true;
    double speed_;            // simulated seconds per wall second
    double time_s_ = 0.0;     // the clock, simulated seconds
    std::size_t shown_ = static_cast<std::size_t>(-1);
};

}  // namespace troupe::view
