// trial_picture.hpp: each frame, the feed's messages of now through the scene
// and the painter. The messages go through their wire bytes (encoded here,
// decoded by the scene) so that the scene sees exactly what a recording holds.
#include "trial_picture.hpp"

#include <stdexcept>

namespace troupe {

namespace {
constexpr const char* kChannelPrefix = "TROUPE";  // the scene's and the feed's alone: nothing is sent anywhere
constexpr std::int64_t kTrialId = 1;              // one trial per picture
}  // namespace

TrialFeed::DriverFacts TrialPicture::SceneOutlet::facts() const {
    TrialFeed::DriverFacts f;
    f.robots_attached = trial_.sim().robot_count();
    return f;
}

template <class Msg>
void TrialPicture::SceneOutlet::take(const std::string& channel, const Msg& msg) {
    const int size = msg.getEncodedSize();
    bytes_.resize(static_cast<std::size_t>(size));
    if (msg.encode(bytes_.data(), 0, size) != size ||
        !scene_.take(channel, bytes_.data(), bytes_.size(), trial_.sim().sim_time_s()))
        throw std::logic_error("the viewer's scene did not take the trial's " + channel + " message");
}

TrialPicture::TrialPicture(const Trial& trial, int trail_frames)
    : trial_(trial), scene_(kChannelPrefix), outlet_(trial, scene_),
      feed_(outlet_, kChannelPrefix, kTrialId, FeedSchedule{.status_every = 0, .snapshot_every = 0, .snapshot_hz = 0.0}, false),
      painter_(trail_frames) {}

view::RgbFrame TrialPicture::rgb(int width_px) {
    const WorldDef& world = trial_.world();
    if (!geometry_sent_ || world.robots.size() != geometry_robots_ || world.pucks.size() != geometry_pucks_) {
        feed_.publish_geometry(trial_);
        geometry_sent_ = true;
        geometry_robots_ = world.robots.size();
        geometry_pucks_ = world.pucks.size();
    }
    using S = troupe_lcm::trial_status_t;
    if (trial_.finished()) feed_.publish_status(trial_, S::FINISHED, std::string(name_of(trial_.end_reason())));
    else feed_.publish_status(trial_, S::RUNNING);
    feed_.publish_snapshot(trial_);
    return painter_.paint(scene_, width_px);
}

}  // namespace troupe
