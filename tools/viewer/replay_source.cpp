#include "replay_source.hpp"

#include "page_messages.hpp"

#include <chrono>
#include <thread>

namespace troupe::view {

ReplaySource::ReplaySource(LogIndex& log, Scene& scene, std::mutex& scene_mutex, double speed)
    : log_(log), scene_(scene), scene_mutex_(scene_mutex), speed_(speed) {
    std::lock_guard<std::mutex> lock(scene_mutex_);
    scene_.set_util_history(log_.util_history());
    time_s_ = log_.snapshots().front().sim_time_s;
}

void ReplaySource::show(std::size_t index) {
    if (index == shown_) return;
    std::lock_guard<std::mutex> lock(scene_mutex_);
    log_.load(index, scene_);
    shown_ = index;
}

void ReplaySource::run(const std::atomic<bool>& stop) {
    using Clock = std::chrono::steady_clock;
    auto last = Clock::now();
    while (!stop) {
        std::this_thread::sleep_for(std::chrono::milliseconds(15));
        const auto now = Clock::now();
        const double dt = std::chrono::duration<double>(now - last).count();
        last = now;
        std::lock_guard<std::mutex> lock(clock_mutex_);
        const double end = log_.snapshots().back().sim_time_s;
        if (playing_) time_s_ = std::min(end, time_s_ + dt * speed_);
        if (time_s_ >= end) playing_ = false;
        show(log_.at_or_before(log_.snapshots()[log_.at_time(time_s_)].step));
    }
}

std::string ReplaySource::command(const nlohmann::json& msg) {
    const ReplayCommand c = parse_replay_command(msg);
    std::lock_guard<std::mutex> lock(clock_mutex_);
    // A step that cannot be shown (a re-simulation that diverges from its recording) is the page's
    // error here; the clock, showing it next, ends the replay with it.
    try {
        return apply(c);
    } catch (const std::exception& e) {
        playing_ = false;
        return e.what();
    }
}

std::string ReplaySource::apply(const ReplayCommand& c) {
    using K = ReplayCommand::Kind;
    switch (c.kind) {
        case K::Play:
            if (time_s_ >= log_.snapshots().back().sim_time_s) time_s_ = log_.snapshots().front().sim_time_s;
            playing_ = true;
            break;
        case K::Pause: playing_ = false; break;
        case K::Seek: {
            const std::size_t i = log_.at_or_before(c.step);
            time_s_ = log_.snapshots()[i].sim_time_s;
            show(i);
            break;
        }
        case K::Step: {
            playing_ = false;
            const std::size_t i = std::min(log_.snapshots().size() - 1, (shown_ == static_cast<std::size_t>(-1) ? 0 : shown_ + 1));
            time_s_ = log_.snapshots()[i].sim_time_s;
            show(i);
            break;
        }
        case K::Speed: speed_ = c.speed; break;
    }
    return "";
}

nlohmann::json ReplaySource::frame_extra() const {
    std::lock_guard<std::mutex> lock(clock_mutex_);
    return {{"first_step", log_.first_step()}, {"last_step", log_.last_step()}, {"playing", playing_}, {"speed", speed_},
            {"snapshots", log_.snapshots().size()}};
}

}  // namespace troupe::view
