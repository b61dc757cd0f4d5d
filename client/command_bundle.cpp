// Commands kept in one message from pass to pass (their strings keep their
// capacity); a bundle goes out early when the next command would not fit a datagram.
#include "command_bundle.hpp"

namespace troupe::client {

namespace {
constexpr std::int64_t kDatagramBytes = 65499;  // LCM's largest unfragmented message: channel, NUL and payload
constexpr std::int64_t kHeadBytes = 8 + 4;       // fingerprint, commands_count
}  // namespace

void CommandBundle::add(lcm::LCM& via, const troupe_lcm::robot_cmd_t& cmd) {
    const std::int64_t size = cmd._getEncodedSizeNoHash();
    const std::int64_t limit = kDatagramBytes - static_cast<std::int64_t>(channel_.size()) - 1;
    if (msg_.commands_count > 0 && (bytes_ + size > limit || &via != via_)) flush();
    if (msg_.commands_count == 0) bytes_ = kHeadBytes;
    via_ = &via;
    const auto k = static_cast<std::size_t>(msg_.commands_count);
    if (msg_.commands.size() <= k) msg_.commands.resize(k + 1);
    msg_.commands[k] = cmd;
    ++msg_.commands_count;
    bytes_ += size;
}

void CommandBundle::flush() {
    if (msg_.commands_count == 0 || !via_) return;
    via_->publish(channel_, &msg_);
    msg_.commands_count = 0;
}

}  // namespace troupe::client
