// troupe-view's live side: joins a trial's LCM traffic and keeps the Scene
// up to date; the page's buttons become supervisor messages to the server
// (pause, resume, single step, end trial), stamped with the trial's id.
#pragma once

#include "channels.hpp"
#include "message_auth.hpp"
#include "scene.hpp"
#include "web_server.hpp"

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

namespace troupe::view {

class LiveSource final : public Controls {
public:
    // Throws std::runtime_error when LCM cannot be opened at url. inspect_url: the
    // trial's own URL when url is the server's --monitor-url ("" when url is the
    // trial's): it is joined only while a page shows a robot's readings or the lasers.
    LiveSource(const std::string& url, const std::string& inspect_url, const std::string& channel_prefix, Scene& scene,
               std::mutex& scene_mutex, TrialSecret secret = {});

    // Handles traffic until stop is set; asks the server for the geometry
    // while it has not been heard.
    void run(const std::atomic<bool>& stop);

    std::string command(const nlohmann::json& cmd) override;
    void want_detail(bool wanted) override { detail_wanted_ = wanted; }

private:
    void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    void publish_supervisor(std::int8_t action, std::int32_t steps, std::int64_t trial_id);

    lcm::LCM lcm_;
    std::string inspect_url_;
    std::unique_ptr<lcm::LCM> inspect_;  // the trial's own traffic, while wanted
    std::atomic<bool> detail_wanted_{false};
    Channels channels_;
    Scene& scene_;
    std::mutex& scene_mutex_;
    std::mutex publish_mutex_;
    SupervisorSigner signer_;  // guarded by publish_mutex_
};

}  // namespace troupe::view
