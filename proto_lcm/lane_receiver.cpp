#include "lane_receiver.hpp"

#include "lcm_lanes.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

namespace troupe {

namespace {

// LCM's UDP multicast wire format.
constexpr std::uint32_t kShortMagic = 0x4c433032;     // "LC02": a whole message in one datagram
constexpr std::uint32_t kFragmentMagic = 0x4c433033;  // "LC03": one fragment of a larger one
constexpr std::size_t kShortHeaderBytes = 8;          // magic, sequence number
constexpr std::size_t kMaxChannelBytes = 63;          // LCM's longest channel name
constexpr std::size_t kMaxDatagramBytes = 65536;
// Channels remembered with their matches; past this (a flood of made-up names) each is matched anew.
constexpr std::size_t kMaxCachedChannels = 4096;
// Datagrams one handle() reads at most, and for how long, so that other sockets polled beside this
// one are not starved, nor the caller's own timers under a flood (each datagram costs its handlers' checks).
constexpr int kMaxDatagramsPerHandle = 4096;
constexpr auto kMaxHandleTime = std::chrono::milliseconds(5);

std::uint32_t read_be32(const std::uint8_t* p) {
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

// The recv_buf_size option of a URL's options ("?a=1&recv_buf_size=N"), 0 when absent or not a number.
int receive_buffer_option(const std::string& options) {
    const std::string key = "recv_buf_size=";
    const std::size_t at = options.find(key);
    if (at == std::string::npos || (at > 0 && options[at - 1] != '?' && options[at - 1] != '&')) return 0;
    long bytes = 0;
    for (std::size_t k = at + key.size(); k < options.size() && options[k] != '&'; ++k) {
        if (options[k] < '0' || options[k] > '9' || bytes > (1L << 30)) return 0;
        bytes = bytes * 10 + (options[k] - '0');
    }
    return static_cast<int>(bytes);
}

std::int64_t now_us() {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

LaneReceiver::LaneReceiver(const std::string& url) : buffer_(kMaxDatagramBytes) {
    const auto u = parse_udpm_url(url);
    in_addr group{};
    if (!u || ::inet_pton(AF_INET, u->group.c_str(), &group) != 1 || !IN_MULTICAST(ntohl(group.s_addr))) {
        error_ = "'" + url + "' is not a udpm URL with a multicast group";
        return;
    }
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) {
        error_ = std::string("socket: ") + std::strerror(errno);
        return;
    }
    auto fail = [&](const char* what) {
        error_ = std::string(what) + ": " + std::strerror(errno) + " (" + url + ")";
        ::close(fd);
    };
    // As LCM does: every process on the URL binds the same port and hears every datagram.
    const int one = 1;
    if (::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) < 0) {
        fail("SO_REUSEADDR");
        return;
    }
    if (const int bytes = receive_buffer_option(u->options); bytes > 0)
        ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);  // the kernel caps it at net.core.rmem_max
    ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);       // each datagram then says how many were dropped
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_ANY);
    addr.sin_port = htons(static_cast<std::uint16_t>(u->port));
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) {
        fail("bind");
        return;
    }
    ip_mreq membership{};
    membership.imr_multiaddr = group;
    membership.imr_interface.s_addr = htonl(INADDR_ANY);
    if (::setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &membership, sizeof membership) < 0) {
        fail("IP_ADD_MEMBERSHIP");
        return;
    }
    fd_ = fd;
}

LaneReceiver::~LaneReceiver() {
    if (fd_ >= 0) ::close(fd_);
}

void LaneReceiver::subscribe(const std::string& channel_regex, Handler handler) {
    subscriptions_.push_back({std::regex(channel_regex, std::regex::extended), std::move(handler)});
    matches_.clear();
}

const std::vector<std::size_t>& LaneReceiver::handlers_of(const std::string& channel) {
    if (auto it = matches_.find(channel); it != matches_.end()) return it->second;
    std::vector<std::size_t> found;
    for (std::size_t k = 0; k < subscriptions_.size(); ++k)
        if (std::regex_match(channel, subscriptions_[k].pattern)) found.push_back(k);
    if (matches_.size() < kMaxCachedChannels) return matches_.emplace(channel, std::move(found)).first->second;
    uncached_ = std::move(found);
    return uncached_;
}

LcmDatagram parse_lcm_datagram(const std::uint8_t* datagram, std::size_t size) {
    LcmDatagram d;
    if (size < kShortHeaderBytes) return d;
    const std::uint32_t magic = read_be32(datagram);
    if (magic == kFragmentMagic) {
        d.kind = LcmDatagram::Kind::Fragment;
        return d;
    }
    if (magic != kShortMagic) return d;
    const auto* channel = reinterpret_cast<const char*>(datagram + kShortHeaderBytes);
    const std::size_t room = std::min(size - kShortHeaderBytes, kMaxChannelBytes + 1);
    const auto* nul = static_cast<const char*>(std::memchr(channel, '\0', room));
    if (!nul || nul == channel) return d;
    d.kind = LcmDatagram::Kind::Message;
    d.channel = std::string_view(channel, static_cast<std::size_t>(nul - channel));
    const std::size_t payload_at = kShortHeaderBytes + d.channel.size() + 1;
    d.payload = datagram + payload_at;
    d.payload_size = size - payload_at;
    return d;
}

bool LaneReceiver::dispatch(const std::uint8_t* datagram, std::size_t size, std::int64_t recv_utime) {
    const LcmDatagram d = parse_lcm_datagram(datagram, size);
    if (d.kind == LcmDatagram::Kind::Fragment) {
        ++counters_.fragments;
        return false;
    }
    if (d.kind == LcmDatagram::Kind::NotLcm) {
        ++counters_.not_lcm;
        return false;
    }
    channel_.assign(d.channel);
    const std::vector<std::size_t>& targets = handlers_of(channel_);
    if (targets.empty()) {
        ++counters_.unheard;
        return false;
    }
    // LCM's handlers take a mutable pointer; they only read it.
    const lcm::ReceiveBuffer rbuf{const_cast<std::uint8_t*>(d.payload), static_cast<std::uint32_t>(d.payload_size), recv_utime};
    for (std::size_t k : targets) subscriptions_[k].handler(&rbuf, channel_);
    return true;
}

int LaneReceiver::handle() {
    if (fd_ < 0) return -1;
    int handled = 0;
    iovec data{buffer_.data(), buffer_.size()};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(std::uint32_t))];
    const auto started = std::chrono::steady_clock::now();
    for (int n = 0; n < kMaxDatagramsPerHandle; ++n) {
        if (n % 32 == 31 && std::chrono::steady_clock::now() - started > kMaxHandleTime) break;
        msghdr msg{};
        msg.msg_iov = &data;
        msg.msg_iovlen = 1;
        msg.msg_control = control;
        msg.msg_controllen = sizeof control;
        const ssize_t got = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
        if (got < 0) break;  // EAGAIN: nothing more waiting (any other error: the next poll says so again)
        ++counters_.datagrams;
        for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c))
            if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
                std::uint32_t drops = 0;  // the socket's drops so far, when this datagram was queued
                std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
                counters_.dropped = std::max<std::int64_t>(counters_.dropped, drops);
            }
        handled += dispatch(buffer_.data(), static_cast<std::size_t>(got), now_us());
    }
    return handled;
}

}  // namespace troupe
