#include "live_source.hpp"

#include "lcm_lanes.hpp"
#include "page_messages.hpp"

#include <troupe_lcm/supervisor_cmd_t.hpp>

#include <chrono>
#include <stdexcept>
#include <thread>
#include <utility>

namespace troupe::view {

namespace {
constexpr int kBatchMs = 15;
constexpr int kBatchQueue = 4096;  // messages per subscription between two batches
double wall_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

LiveSource::LiveSource(const std::string& url, const std::string& inspect_url, const std::string& channel_prefix,
                       Scene& scene, std::mutex& scene_mutex, TrialSecret secret)
    : lcm_(url_to_listen_on(url)), inspect_url_(inspect_url), channels_(channel_prefix), scene_(scene), scene_mutex_(scene_mutex),
      signer_(std::move(secret)) {
    if (!lcm_.good()) throw std::runtime_error("cannot open LCM at '" + url + "' (is there a multicast route?)");
    // Only what the page shows: not the robots' commands, nor attach traffic.
    // LCM keeps 30 messages per subscription and drops what comes after, so a batch (see run)
    // could miss the newest snapshot, the one that matters: the queues hold a batch's worth.
    for (const std::string& channel : {channels_.geometry(), channels_.world(), channels_.status()})
        lcm_.subscribe(channel, &LiveSource::on_message, this)->setQueueCapacity(kBatchQueue);
    if (inspect_url_.empty())
        lcm_.subscribe(channels_.every_robots_data_and_state(), &LiveSource::on_message, this)->setQueueCapacity(kBatchQueue);
}

void LiveSource::on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    std::lock_guard<std::mutex> lock(scene_mutex_);
    scene_.take(channel, rbuf->data, rbuf->data_size, wall_s());
}

void LiveSource::run(const std::atomic<bool>& stop) {
    auto next_request = std::chrono::steady_clock::now();
    while (!stop) {
        // Read in batches, not each datagram as it comes: a fast lock-step trial sends tens of
        // thousands a second and a viewer needs the latest of each, 30 times a second. Waking for
        // each would take CPU from the trial; what the socket cannot hold meanwhile is dropped
        // by the kernel, and the next snapshot replaces it.
        std::this_thread::sleep_for(std::chrono::milliseconds(kBatchMs));
        while (!stop && lcm_.handleTimeout(0) > 0) {}
        if (!inspect_url_.empty()) {
            if (detail_wanted_ && !inspect_) {
                inspect_ = std::make_unique<lcm::LCM>(url_to_listen_on(inspect_url_));
                if (inspect_->good())
                    inspect_->subscribe(channels_.every_robots_data_and_state(), &LiveSource::on_message, this)->setQueueCapacity(kBatchQueue);
                else inspect_.reset();
            } else if (!detail_wanted_ && inspect_) {
                inspect_.reset();  // leave the trial's traffic: watching costs it nothing again
            }
            while (!stop && inspect_ && inspect_->handleTimeout(0) > 0) {}
        }
        bool known = false;
        {
            std::lock_guard<std::mutex> lock(scene_mutex_);
            known = scene_.has_geometry();
        }
        // A viewer started after the server missed the geometry: ask for it (trial id 0 is allowed here).
        if (!known && std::chrono::steady_clock::now() >= next_request) {
            publish_supervisor(troupe_lcm::supervisor_cmd_t::SEND_GEOMETRY, 0, 0);
            next_request = std::chrono::steady_clock::now() + std::chrono::seconds(1);
        }
    }
}

void LiveSource::publish_supervisor(std::int8_t action, std::int32_t steps, std::int64_t trial_id) {
    troupe_lcm::supervisor_cmd_t cmd{};
    cmd.trial_id = trial_id;
    cmd.action = action;
    cmd.steps = steps;
    std::lock_guard<std::mutex> lock(publish_mutex_);
    signer_.sign(cmd);
    lcm_.publish(channels_.supervisor(), &cmd);
}

std::string LiveSource::command(const nlohmann::json& msg) {
    using S = troupe_lcm::supervisor_cmd_t;
    using K = LiveCommand::Kind;
    const LiveCommand c = parse_live_command(msg);
    std::int64_t trial = 0;
    {
        std::lock_guard<std::mutex> lock(scene_mutex_);
        trial = scene_.trial_id();
    }
    if (trial == 0) return "no trial heard yet";
    switch (c.kind) {
        case K::Pause: publish_supervisor(S::PAUSE, 0, trial); break;
        case K::Resume: publish_supervisor(S::RESUME, 0, trial); break;
        case K::Step: publish_supervisor(S::STEP, c.steps, trial); break;
        case K::End: publish_supervisor(S::END_TRIAL, 0, trial); break;
    }
    return "";
}

}  // namespace troupe::view
