// A recording of an in-process trial: an LCM event log (lcm-logger's format)
// with the channels, messages and order of a trial recorded over LCM, stamped
// with simulated time, so that troupe-view --replay, troupe-view render and
// lcm-logplayer (at simulated pace) take it as they take the other.
// GEOMETRY, STATUS and WORLD come from the server's own feed (server/io/trial_feed.hpp)
// on the schedule given, the one troupe-run gives troupe-server; each robot's
// DATA, CMD and STATE of every step from robot_step(). The events go to a
// file, or to any EventSink (a re-simulation keeps them in memory,
// resim_playback.hpp); while the sink wants none, no message is encoded to bytes.
#pragma once

#include "channels.hpp"
#include "controller.hpp"
#include "event_log.hpp"
#include "trial.hpp"
#include "trial_feed.hpp"

#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/robot_data_t.hpp>

#include <memory>
#include <string>
#include <vector>

namespace troupe {

class TrialRecorder final : public TrialFeed::Outlet {
public:
    // Throws std::runtime_error when path cannot be written.
    TrialRecorder(const std::string& path, std::string channel_prefix, std::int64_t trial_id, FeedSchedule schedule);
    // Into sink, which outlives the recorder.
    TrialRecorder(EventSink& sink, std::string channel_prefix, std::int64_t trial_id, FeedSchedule schedule);

    // Records trial from its start on: its feed is added as a hook (before the first step; InProcessTrial::record does).
    void watch(Trial& trial);
    // One robot's step: the readings it got, the command it sent, why.
    void robot_step(const Trial& trial, int robot, const troupe_lcm::robot_data_t& data, const troupe_lcm::robot_cmd_t& cmd,
                    const client::Controller& controller);

    std::int64_t trial_id() const { return feed_.trial_id(); }

    // TrialFeed::Outlet: into the log, at the trial's simulated time.
    void publish(const std::string& c, const troupe_lcm::world_geometry_t& m) override { write(c, m); }
    void publish(const std::string& c, const troupe_lcm::trial_status_t& m) override { write(c, m); }
    void publish(const std::string& c, const troupe_lcm::world_snapshot_t& m) override { write(c, m); }
    // Always: the feed's snapshots are made (and its encoder's table of behaviour names kept) even
    // while the sink wants none, so that what it writes afterwards is what it would have written.
    bool records() const override { return true; }
    void record(const std::string& c, const troupe_lcm::world_snapshot_t& m) override { write(c, m); }
    // No robot of a trial in one process is ever detached, none of its messages refused.
    TrialFeed::DriverFacts facts() const override;
    void mark_attached(std::vector<std::uint8_t>& attached) const override { attached.assign(attached.size(), 1); }

private:
    template <class Msg>
    void write(const std::string& channel, const Msg& msg) {
        if (!sink_.wanted()) return;
        sink_.write(channel, msg, static_cast<std::int64_t>(trial_->sim().sim_time_s() * 1e6 + 0.5));
    }

    std::unique_ptr<EventLogWriter> file_;  // the sink, when the recorder writes a file
    EventSink& sink_;
    Channels channels_;
    TrialFeed feed_;
    const Trial* trial_ = nullptr;  // the trial being recorded (watch())
};

}  // namespace troupe
