// The observers' schedule of trial_feed.hpp: one decision per step, made once
// (schedule_step_), so that a hook called again for a step sends nothing twice.
#include "trial_feed.hpp"

#include "channels.hpp"

namespace troupe {

TrialFeed::TrialFeed(Outlet& outlet, const std::string& channel_prefix, std::int64_t trial_id, FeedSchedule schedule,
                     bool announces_end)
    : outlet_(outlet), trial_id_(trial_id), schedule_(schedule), announces_end_(announces_end),
      geometry_channel_(Channels(channel_prefix).geometry()), status_channel_(Channels(channel_prefix).status()),
      world_channel_(Channels(channel_prefix).world()) {}

void TrialFeed::open(const Trial& trial) {
    opened_ = true;
    publish_geometry(trial);
}

void TrialFeed::publish_geometry(const Trial& trial) {
    troupe_lcm::world_geometry_t g{};
    encode_geometry(trial.world(), g);
    g.header = {trial_id_, trial.step_index(), ""};
    outlet_.publish(geometry_channel_, g);
}

void TrialFeed::publish_status(const Trial& trial, std::int8_t state_override, const std::string& end_reason) {
    using T = troupe_lcm::trial_status_t;
    const DriverFacts f = outlet_.facts();
    T s;
    encode_status(trial, state_override >= 0 ? state_override : f.paused ? T::PAUSED : T::RUNNING, f.robots_attached,
                  end_reason, s);
    s.header.trial_id = trial_id_;
    s.rejected_messages = f.rejected_messages;
    s.clamped_commands = f.clamped_commands;
    outlet_.publish(status_channel_, s);
}

void TrialFeed::step_begins(const Trial& trial) {
    const std::int64_t k = trial.step_index();
    if (schedule_step_ == k) return;
    schedule_step_ = k;
    if (!opened_) open(trial);
    else if (k > 0 && k % FeedSchedule::kGeometryEverySteps == 0) publish_geometry(trial);
    if (k > 0 && schedule_.status_every > 0 && k % schedule_.status_every == 0) publish_status(trial);
    if (schedule_.snapshot_every > 0 && k % schedule_.snapshot_every == 0) publish_snapshot(trial);
    else if (schedule_.snapshot_hz > 0.0 && Clock::now() >= next_snapshot_at_) publish_snapshot(trial);
    record_snapshot(trial);
}

void TrialFeed::finished(Trial& trial) {
    // Ended by its last step: that step's schedule as any other's (ended from outside, it has had it).
    if (schedule_step_ >= 0) step_begins(trial);
    if (announces_end_) announce_end(trial);
}

void TrialFeed::announce_end(const Trial& trial) {
    if (publishes_snapshots()) publish_snapshot(trial);
    else record_snapshot(trial);
    publish_status(trial, troupe_lcm::trial_status_t::FINISHED, std::string(name_of(trial.end_reason())));
}

void TrialFeed::encode_snapshot(const Trial& trial) {
    snapshot_.header = {trial_id_, trial.step_index(), ""};
    // Sized by the simulation: a robot that joined this step and has no link yet is not attached.
    attached_.assign(static_cast<std::size_t>(trial.sim().robot_count()), 0);
    outlet_.mark_attached(attached_);
    snapshots_.encode(trial, attached_, snapshot_);
}

void TrialFeed::publish_snapshot(const Trial& trial) {
    encode_snapshot(trial);
    outlet_.publish(world_channel_, snapshot_);
    snapshot_step_ = trial.step_index();
    if (schedule_.snapshot_hz > 0.0)
        next_snapshot_at_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / schedule_.snapshot_hz));
}

// A recording has a snapshot of every step, whatever goes out on the network
// (a snapshot per step there would cost every process of the trial a datagram more).
void TrialFeed::record_snapshot(const Trial& trial) {
    if (!outlet_.records() || snapshot_step_ == trial.step_index()) return;
    encode_snapshot(trial);
    outlet_.record(world_channel_, snapshot_);
    snapshot_step_ = trial.step_index();
}

}  // namespace troupe
