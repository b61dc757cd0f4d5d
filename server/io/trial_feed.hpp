// What observers see of a trial, on one schedule whoever drives it: GEOMETRY,
// STATUS and WORLD snapshots, published and recorded. A TrialHook, so that the
// LCM server and the in-process engine (tools/inprocess) call it at the same
// points of the tick order (server/trial/trial.hpp); where the messages go
// (LCM and the monitor, or an event log alone) and what the status says of the
// driver (attached robots, pause, refused messages) is the Outlet's.
//
// The schedule (docs/PROTOCOL.md, "Channels"), at the start of each step k,
// after the trial's pre_step hooks of k (its world events applied):
//   GEOMETRY  when the feed opens (the server: before it waits for robots; in
//             process: at step 0), then at every k > 0 that is a multiple of 1000;
//   STATUS    at every k > 0 that is a multiple of status_every (0: never);
//   WORLD     published at every multiple of snapshot_every (0: never), else at
//             most snapshot_hz times a wall second; recorded at every step.
// At the end: the final step's schedule (when the trial ended by stepping),
// then, announced once or more by the driver, the final WORLD and a FINISHED STATUS.
#pragma once

#include "lcm_codec.hpp"
#include "trial.hpp"

#include <troupe_lcm/trial_status_t.hpp>
#include <troupe_lcm/world_geometry_t.hpp>
#include <troupe_lcm/world_snapshot_t.hpp>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace troupe {

struct FeedSchedule {
    static constexpr std::int64_t kGeometryEverySteps = 1000;  // for a viewer or a log that joins late
    int status_every = 10;      // steps between periodic STATUS (0: none)
    int snapshot_every = 10;    // steps between published WORLD snapshots (0: none)
    double snapshot_hz = 0.0;   // also publish WORLD at most this often per wall second (0: off)
};

class TrialFeed final : public TrialHook {
public:
    // What a STATUS says of the driver rather than of the trial.
    struct DriverFacts {
        bool paused = false;
        int robots_attached = 0;
        std::int64_t rejected_messages = 0;
        std::int64_t clamped_commands = 0;
    };

    class Outlet {
    public:
        virtual ~Outlet() = default;
        // To every observer (and into the recording, if any).
        virtual void publish(const std::string& channel, const troupe_lcm::world_geometry_t& msg) = 0;
        virtual void publish(const std::string& channel, const troupe_lcm::trial_status_t& msg) = 0;
        virtual void publish(const std::string& channel, const troupe_lcm::world_snapshot_t& msg) = 0;
        // Into the recording alone: a WORLD of every step, whatever goes out.
        virtual bool records() const = 0;
        virtual void record(const std::string& channel, const troupe_lcm::world_snapshot_t& msg) = 0;
        virtual DriverFacts facts() const = 0;
        // attached has one entry per robot of the simulation, all 0: set those attached to 1.
        virtual void mark_attached(std::vector<std::uint8_t>& attached) const = 0;
    };

    // announces_end: the finished hook announces the end once (in process); else the driver calls announce_end().
    TrialFeed(Outlet& outlet, const std::string& channel_prefix, std::int64_t trial_id, FeedSchedule schedule,
              bool announces_end);

    void pre_step(Trial& trial) override { step_begins(trial); }
    void finished(Trial& trial) override;

    // GEOMETRY now: the feed's opening (before the first step), and whenever asked.
    void open(const Trial& trial);
    void publish_geometry(const Trial& trial);
    // STATUS now; state_override < 0: RUNNING or PAUSED, as the driver is.
    void publish_status(const Trial& trial, std::int8_t state_override = -1, const std::string& end_reason = "");
    // The final WORLD (published when snapshots go out, else recorded if not yet) and a FINISHED STATUS.
    void announce_end(const Trial& trial);
    // WORLD now, whatever the schedule: for an observer that asks for the trial as it is
    // (tools/inprocess/trial_picture.hpp), with a feed that is no hook and so sends nothing by itself.
    void publish_snapshot(const Trial& trial);

    std::int64_t trial_id() const { return trial_id_; }

private:
    using Clock = std::chrono::steady_clock;

    void step_begins(const Trial& trial);
    bool publishes_snapshots() const { return schedule_.snapshot_every > 0 || schedule_.snapshot_hz > 0.0; }
    void encode_snapshot(const Trial& trial);
    void record_snapshot(const Trial& trial);

    Outlet& outlet_;
    std::int64_t trial_id_;
    FeedSchedule schedule_;
    bool announces_end_;
    std::string geometry_channel_, status_channel_, world_channel_;
    bool opened_ = false;
    std::int64_t schedule_step_ = -1;   // the last step whose schedule has run
    std::int64_t snapshot_step_ = -1;   // the step of the last WORLD sent or recorded
    Clock::time_point next_snapshot_at_{};
    SnapshotEncoder snapshots_;
    troupe_lcm::world_snapshot_t snapshot_{};
    std::vector<std::uint8_t> attached_;
};

}  // namespace troupe
