// Decodes each bundle into one message kept from bundle to bundle, so that the
// readings' vectors keep their capacity; a link takes its robot's readings by swap.
#include "bundle_reader.hpp"

#include "channels.hpp"
#include "receive.hpp"

#include <utility>

namespace troupe::client {

BundleReader::BundleReader(ClientLanes& lanes, const std::string& channel_prefix, TrialSecret secret) : secret_(std::move(secret)) {
    if (LaneReceiver* lane = lanes.data()) lane->subscribe(Channels(channel_prefix).data_bundle(), &BundleReader::on_bundle, this);
}

void BundleReader::add(RobotLink& link) { links_[link.robot()] = &link; }

void BundleReader::on_bundle(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    if (!drops_.taken(secret_.take_signed(rbuf->data, rbuf->data_size, bundle_))) return;
    const auto count = static_cast<std::size_t>(bundle_.robots_count);
    for (std::size_t k = 0; k < count && k < bundle_.robots.size(); ++k) {
        troupe_lcm::robot_data_t& data = bundle_.robots[k];
        const auto it = links_.find(data.header.robot);
        if (it != links_.end()) it->second->take_data(data);
    }
}

}  // namespace troupe::client
