#include "trial_recorder.hpp"

#include "state_message.hpp"

#include <troupe_lcm/robot_state_t.hpp>

namespace troupe {

TrialRecorder::TrialRecorder(const std::string& path, std::string channel_prefix, std::int64_t trial_id, FeedSchedule schedule)
    : file_(std::make_unique<EventLogWriter>(path)), sink_(*file_), channels_(std::move(channel_prefix)),
      feed_(*this, channels_.prefix(), trial_id, schedule, true) {}

TrialRecorder::TrialRecorder(EventSink& sink, std::string channel_prefix, std::int64_t trial_id, FeedSchedule schedule)
    : sink_(sink), channels_(std::move(channel_prefix)), feed_(*this, channels_.prefix(), trial_id, schedule, true) {}

void TrialRecorder::watch(Trial& trial) {
    trial_ = &trial;
    trial.add_hook(feed_);
}

TrialFeed::DriverFacts TrialRecorder::facts() const {
    TrialFeed::DriverFacts f;
    f.robots_attached = trial_->sim().robot_count();
    return f;
}

void TrialRecorder::robot_step(const Trial& trial, int robot, const troupe_lcm::robot_data_t& data,
                               const troupe_lcm::robot_cmd_t& cmd, const client::Controller& controller) {
    if (!sink_.wanted()) return;
    const std::string& name = trial.world().robots[static_cast<std::size_t>(robot)].name;
    write(channels_.data(name), data);
    write(channels_.command(name), cmd);
    troupe_lcm::robot_state_t state{};
    client::encode_state(controller, data.header, state);
    write(channels_.state(name), state);
}

}  // namespace troupe
