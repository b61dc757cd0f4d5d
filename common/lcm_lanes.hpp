// The LCM URLs of a trial's lanes, derived from its base URL.
//
// Over UDP multicast every socket bound to a port receives every datagram sent
// to it, so a process on the trial's one URL hears every robot's readings and
// commands and throws away all but its own: receive work grows with the square
// of the team. Lanes split the traffic by port (on Linux a socket bound to the
// wildcard address hears a group's datagrams on its port whichever group it
// joined, so the port, not the group, is what separates):
//
//   base port P       control: ATTACH, ATTACH_REPLY, DETACH, STATUS, SUPERVISOR,
//                     GEOMETRY, WORLD, EVENT (small, and rare per step)
//   command lane P+1  every robot's CMD, heard by the server alone
//   state lane P+2    every robot's STATE, heard only by those who watch (the
//                     server when it records or mirrors, a viewer told so)
//   data lane k, P+3+k  DATA for the robots of one robot process
//
// Same multicast group and options (ttl, recv_buf_size) as the base URL, so
// what reaches the base reaches the lanes. docs/PROTOCOL.md, "Lanes".
#pragma once

#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

namespace troupe {

inline constexpr int kMaxDataLanes = 256;       // data lanes a trial may use: P+3 .. P+3+255
inline constexpr int kPortsPerTrial = 3 + kMaxDataLanes;  // base, command lane, state lane, data lanes
inline constexpr const char* kLcmDefaultUrl = "udpm://239.255.76.67:7667?ttl=0";  // LCM's own default

// What "" means as an LCM URL: $LCM_DEFAULT_URL, else LCM's default.
inline std::string effective_lcm_url(const std::string& url) {
    if (!url.empty()) return url;
    const char* env = std::getenv("LCM_DEFAULT_URL");
    return env && *env ? std::string(env) : std::string(kLcmDefaultUrl);
}

struct UdpmUrl {
    std::string group;    // multicast address
    int port = 0;
    std::string options;  // "" or "?ttl=1&..."
    std::string str() const { return "udpm://" + group + ":" + std::to_string(port) + options; }
};

// udpm://GROUP:PORT[?OPTIONS]; nullopt for any other provider or a malformed URL.
inline std::optional<UdpmUrl> parse_udpm_url(std::string_view url) {
    constexpr std::string_view scheme = "udpm://";
    if (url.substr(0, scheme.size()) != scheme) return std::nullopt;
    url.remove_prefix(scheme.size());
    const std::size_t q = url.find('?');
    const std::string_view hostport = url.substr(0, q);
    const std::size_t colon = hostport.rfind(':');
    if (colon == std::string_view::npos || colon == 0 || colon + 1 == hostport.size() || hostport.size() - colon > 6)
        return std::nullopt;
    int port = 0;
    for (char c : hostport.substr(colon + 1)) {
        if (c < '0' || c > '9') return std::nullopt;
        port = port * 10 + (c - '0');
    }
    if (port <= 0 || port > 65535) return std::nullopt;
    UdpmUrl u;
    u.group = std::string(hostport.substr(0, colon));
    u.port = port;
    u.options = q == std::string_view::npos ? "" : std::string(url.substr(q));
    return u;
}

namespace detail {
inline std::string lane_at(const std::string& base, int offset) {
    auto u = parse_udpm_url(effective_lcm_url(base));
    if (!u || u->port + offset > 65535) return "";
    u->port += offset;
    return u->str();
}
}  // namespace detail

// "" when the base URL is not udpm (memq, file, tcpq: no lanes) or the port would overflow.
inline std::string command_lane_url(const std::string& base) { return detail::lane_at(base, 1); }
inline std::string state_lane_url(const std::string& base) { return detail::lane_at(base, 2); }

inline std::string data_lane_url(const std::string& base, int lane) {
    if (lane < 0 || lane >= kMaxDataLanes) return "";
    return detail::lane_at(base, 3 + lane);
}

// The same URL with a larger kernel receive buffer for the socket that opens it (LCM's
// recv_buf_size option; the kernel caps it at net.core.rmem_max). Where a whole team's
// datagrams arrive at once (the server's command lane, a data lane of many robots) the
// default buffer overflows and datagrams are lost, then resent.
inline std::string with_receive_buffer(const std::string& url, int bytes) {
    if (url.find("recv_buf_size=") != std::string::npos) return url;
    return url + (url.find('?') == std::string::npos ? "?" : "&") + "recv_buf_size=" + std::to_string(bytes);
}
inline constexpr int kLaneReceiveBufferBytes = 4 << 20;

// The URL to open an LCM instance that listens at: on udpm with the lanes' receive buffer.
// Where a burst arrives while the receiving thread waits for a core, the kernel's default
// buffer (208 KiB) overflows: every robot's attach reply, heard by every process at the
// start (1,024 of them are asked for again), or a log played at full speed to a viewer.
// Lanes are still derived from the URL as given.
inline std::string url_to_listen_on(const std::string& url) {
    const std::string effective = effective_lcm_url(url);
    return parse_udpm_url(effective) ? with_receive_buffer(effective, kLaneReceiveBufferBytes) : url;
}

// Which data lane of base a requested URL names, and if none, why not.
//
// A lane is a multicast group and a port: those decide which datagrams a socket
// receives, so those must be the lane's. The options are compared as a set, and
// only those that decide nothing about it may differ: `ttl` is how far the
// sender's own datagrams travel (the server sends a lane's DATA with the trial's
// ttl, whatever a robot asks: a request cannot widen the trial's reach), and
// `recv_buf_size` is the kernel buffer of the asking process's own socket. Both
// are per socket, as on any UDP host, so a robot may set them as its host needs.
// Any other option is refused: the server cannot tell what it would mean.
// docs/PROTOCOL.md, "Lanes".
struct DataLaneMatch {
    int lane = -1;    // 0 .. kMaxDataLanes-1, or -1
    std::string why;  // when lane is -1: what is wrong with the URL, for the attach reply's reason
};

inline DataLaneMatch match_data_lane(const std::string& base, const std::string& url) {
    const std::string effective = effective_lcm_url(base);
    const auto b = parse_udpm_url(effective);
    if (!b) return {-1, "the trial's URL '" + effective + "' is not udpm, so it has no data lanes"};
    const auto u = parse_udpm_url(url);
    const std::string lanes = "this trial's data lanes are udpm://" + b->group + ":" + std::to_string(b->port + 3) + " to :" +
                              std::to_string(b->port + 2 + kMaxDataLanes);
    if (!u) return {-1, "'" + url + "' is not a udpm://GROUP:PORT URL; " + lanes};
    if (u->group != b->group) return {-1, "'" + url + "' names group " + u->group + ", not the trial's; " + lanes};
    const int lane = u->port - b->port - 3;
    if (lane < 0 || lane >= kMaxDataLanes || data_lane_url(base, lane).empty())
        return {-1, "'" + url + "' names port " + std::to_string(u->port) + ", not a data lane's; " + lanes};
    std::string_view options = u->options;
    if (!options.empty()) options.remove_prefix(1);  // the '?'
    while (!options.empty()) {
        const std::size_t amp = options.find('&');
        const std::string_view option = options.substr(0, amp);
        const std::string_view key = option.substr(0, option.find('='));
        if (!option.empty() && key != "ttl" && key != "recv_buf_size")
            return {-1, "'" + url + "' has option '" + std::string(option) +
                            "': a data lane takes only ttl and recv_buf_size, which do not change which lane it is"};
        options = amp == std::string_view::npos ? std::string_view() : options.substr(amp + 1);
    }
    return {lane, ""};
}

// Which data lane of base the URL is (-1: none). A server accepts no other
// data URL from an attach request: a message cannot make it open arbitrary sockets.
inline int data_lane_of(const std::string& base, const std::string& url) { return match_data_lane(base, url).lane; }

}  // namespace troupe
