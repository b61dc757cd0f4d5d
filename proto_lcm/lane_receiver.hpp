// A lane's multicast socket, read in the thread that handles it.
//
// An lcm::LCM instance on udpm has a receive thread of its own: it reads each
// datagram, queues it and wakes the handling thread through a pipe, so every
// datagram costs two thread wake-ups. In lock-step each process waits for
// every datagram of a round (the server for each robot's CMD, a robot for its
// DATA), so on a machine with few cores that hand-off is a large part of a
// round. A LaneReceiver hears one udpm URL itself: poll its getFileno(), then
// handle() reads every datagram waiting and calls the matching handlers at once.
//
// It speaks LCM's UDP multicast wire format (a short message: magic "LC02",
// sequence number, channel, NUL, payload) and joins the group the way LCM does
// (SO_REUSEADDR, the wildcard address, the URL's recv_buf_size), so LCM's own
// tools and processes bound to the same URL hear the same traffic beside it.
// Fragmented messages (over 64 KiB; no troupe message on a lane is) and
// datagrams that are not LCM are counted and dropped. The kernel says how many
// datagrams it dropped for a full receive buffer (SO_RXQ_OVFL), so that a
// reader knows when what it waits for may have been among them (a flood).
// Sending stays with LCM.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <regex>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace troupe {

// One datagram of LCM's UDP multicast wire format, taken apart.
struct LcmDatagram {
    enum class Kind { Message, Fragment, NotLcm };
    Kind kind = Kind::NotLcm;
    std::string_view channel;  // a Message's (views the datagram)
    const std::uint8_t* payload = nullptr;
    std::size_t payload_size = 0;
};
LcmDatagram parse_lcm_datagram(const std::uint8_t* datagram, std::size_t size);

class LaneReceiver {
public:
    using Handler = std::function<void(const lcm::ReceiveBuffer*, const std::string&)>;

    // url: udpm://GROUP:PORT[?recv_buf_size=N&...]. Check good() before use.
    explicit LaneReceiver(const std::string& url);
    ~LaneReceiver();
    LaneReceiver(const LaneReceiver&) = delete;
    LaneReceiver& operator=(const LaneReceiver&) = delete;

    bool good() const { return fd_ >= 0; }
    // Why the socket could not be opened ("" when good).
    const std::string& error() const { return error_; }
    int getFileno() const { return fd_; }

    // Calls handler for every message whose whole channel matches the regular
    // expression (POSIX extended, as lcm::LCM::subscribe; std::regex_error for
    // one that is not). Subscribe before handling: a handler must not subscribe.
    void subscribe(const std::string& channel_regex, Handler handler);
    template <class H>
    void subscribe(const std::string& channel_regex, void (H::*fn)(const lcm::ReceiveBuffer*, const std::string&), H* object) {
        subscribe(channel_regex, [fn, object](const lcm::ReceiveBuffer* rbuf, const std::string& channel) { (object->*fn)(rbuf, channel); });
    }

    // Reads every datagram waiting (none: returns 0 at once) and hands each
    // message to its handlers; returns how many messages were handled.
    int handle();
    // Hands one datagram, as read from the socket, to the handlers its channel
    // matches; false when it is not a whole LCM message or nobody hears it.
    bool dispatch(const std::uint8_t* datagram, std::size_t size, std::int64_t recv_utime);

    struct Counters {
        std::int64_t datagrams = 0;   // read from the socket
        std::int64_t not_lcm = 0;     // too short, a foreign magic, no channel end: dropped
        std::int64_t fragments = 0;   // part of a fragmented message: dropped
        std::int64_t unheard = 0;     // a channel nobody here subscribed to
        std::int64_t dropped = 0;     // dropped by the kernel, its receive buffer full (as of the last datagram read)
    };
    const Counters& counters() const { return counters_; }

private:
    struct Subscription {
        std::regex pattern;
        Handler handler;
    };
    // The subscriptions a channel matches, worked out once per channel name.
    const std::vector<std::size_t>& handlers_of(const std::string& channel);

    int fd_ = -1;
    std::string error_;
    std::vector<Subscription> subscriptions_;
    std::unordered_map<std::string, std::vector<std::size_t>> matches_;
    std::vector<std::size_t> uncached_;
    std::vector<std::uint8_t> buffer_;
    std::string channel_;
    Counters counters_;
};

}  // namespace troupe
