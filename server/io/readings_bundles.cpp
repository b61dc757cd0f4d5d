// Packing robots into bundles in the order they come, a bundle sent as soon
// as the next robot would make it larger than a datagram.
#include "readings_bundles.hpp"

#include <utility>

namespace troupe {

namespace {
// A bundle's bytes before its robots: fingerprint, trial_id, step, robots_count.
constexpr std::int64_t kBundleHeadBytes = 8 + 8 + 8 + 4;
}  // namespace

void ReadingsBundles::begin(std::int64_t trial_id, std::int64_t step) {
    trial_id_ = trial_id;
    step_ = step;
}

troupe_lcm::robot_data_t& ReadingsBundles::next(int lane) {
    if (lanes_.size() <= static_cast<std::size_t>(lane)) lanes_.resize(static_cast<std::size_t>(lane) + 1);
    return spare_;
}

void ReadingsBundles::add(int lane, const std::string& data_channel) {
    Lane& l = lanes_[static_cast<std::size_t>(lane)];
    const std::int64_t size = spare_._getEncodedSizeNoHash();
    // With a secret the bundle's MAC follows it in the same datagram.
    const std::int64_t limit = kBundleDatagramBytes - static_cast<std::int64_t>(channel_.size()) - 1 - net_.mac_trailer_bytes();
    net_.record_only(data_channel, spare_);
    net_.mirror_sent(data_channel, spare_);
    if (kBundleHeadBytes + size > limit) {
        // Too large for any bundle: this robot's readings go out alone, as without bundles
        // (on the lane only: the recording has them already).
        net_.send(net_.data_lcm(lane), data_channel, spare_);
        return;
    }
    if (l.open && l.bytes + size > limit) send(lane);
    if (!l.open) {
        l.open = true;
        l.bytes = kBundleHeadBytes;
        l.msg.trial_id = trial_id_;
        l.msg.step = step_;
        l.msg.robots_count = 0;
    }
    auto& robots = l.msg.robots;
    const auto k = static_cast<std::size_t>(l.msg.robots_count);
    if (robots.size() <= k) robots.resize(k + 1);
    // A swap, not a copy: the slot's old vectors come back to be filled with the next robot's readings.
    std::swap(robots[k], spare_);
    ++l.msg.robots_count;
    l.bytes += size;
}

void ReadingsBundles::send(int lane) {
    Lane& l = lanes_[static_cast<std::size_t>(lane)];
    // Sent on the lane only: the recording holds each robot's readings as its own robot_data_t.
    net_.send(net_.data_lcm(lane), channel_, l.msg);
    l.open = false;
}

void ReadingsBundles::flush() {
    for (std::size_t lane = 0; lane < lanes_.size(); ++lane)
        if (lanes_[lane].open) send(static_cast<int>(lane));
}

}  // namespace troupe
