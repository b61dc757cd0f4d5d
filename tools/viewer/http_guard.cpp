#include "http_guard.hpp"

#include <cerrno>
#include <cstdint>
#include <stdexcept>
#include <sys/random.h>

namespace troupe::view {

namespace {

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return out;
}

bool is_ipv4(std::string_view s) {
    int parts = 0, digits = 0;
    for (const char c : s) {
        if (c == '.') {
            if (digits == 0) return false;
            ++parts;
            digits = 0;
        } else if (c >= '0' && c <= '9') {
            if (++digits > 3) return false;
        } else {
            return false;
        }
    }
    return digits > 0 && parts == 3;
}

bool is_bracketed_ipv6(std::string_view s) {
    if (s.size() < 4 || s.front() != '[' || s.back() != ']') return false;
    for (const char c : s.substr(1, s.size() - 2))
        if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || c == ':' || c == '.')) return false;
    return true;
}

bool binds_every_interface(const std::string& bind) { return bind == "0.0.0.0" || bind == "::" || bind == "[::]"; }

// host is a Host header's value (or an origin's host part), lower case: "127.0.0.1:8080".
// A loopback name goes with any port: a port forwarded to the viewer (ssh -L 9000:127.0.0.1:8080)
// is named by its own number, and rebinding needs a foreign name; control still needs the token.
bool names_the_viewer(const std::string& host, const GuardConfig& config) {
    std::string name = host, port;
    const std::size_t colon = host.rfind(':');
    const std::size_t bracket = host.rfind(']');
    const bool has_port = colon != std::string::npos && (bracket == std::string::npos || colon > bracket);
    if (has_port) {
        port = host.substr(colon + 1);
        name = host.substr(0, colon);
        if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) return false;
    }
    if (name == "localhost" || name == "127.0.0.1" || name == "[::1]") return true;
    // Any other name: the viewer's own port, which a browser leaves out only when it is 80.
    if (has_port ? port != std::to_string(config.port) : config.port != 80) return false;
    const std::string bind = lower(config.bind);
    if (binds_every_interface(bind)) return is_ipv4(name) || is_bracketed_ipv6(name);  // an address, never a name
    if (bind.find(':') != std::string::npos && bind.front() != '[') return name == "[" + bind + "]";
    return !name.empty() && name == bind;
}

GuardVerdict refuse(int status, std::string reason) { return {status, std::move(reason), false}; }

}  // namespace

std::string make_token() {
    std::uint8_t bytes[16];
    std::size_t got = 0;
    while (got < sizeof bytes) {
        const ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw std::runtime_error("no random source for the page's token (getrandom failed)");
        got += static_cast<std::size_t>(n);
    }
    static const char hex[] = "0123456789abcdef";
    std::string token;
    for (const std::uint8_t b : bytes) {
        token += hex[b >> 4];
        token += hex[b & 0x0F];
    }
    return token;
}

bool same_secret(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    unsigned char diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i) diff = static_cast<unsigned char>(diff | (a[i] ^ b[i]));
    return diff == 0;
}

const std::string* find_header(const HttpRequest& request, std::string_view name) {
    const std::string want = lower(name);
    for (const auto& [key, value] : request.headers)
        if (lower(key) == want) return &value;
    return nullptr;
}

std::string query_value(std::string_view query, std::string_view key) {
    while (!query.empty()) {
        const std::size_t amp = query.find('&');
        const std::string_view pair = query.substr(0, amp);
        const std::size_t eq = pair.find('=');
        if (pair.substr(0, eq) == key) return eq == std::string_view::npos ? "" : std::string(pair.substr(eq + 1));
        if (amp == std::string_view::npos) break;
        query.remove_prefix(amp + 1);
    }
    return "";
}

GuardVerdict check_request(const HttpRequest& request, const GuardConfig& config) {
    if (request.method != "GET" && request.method != "HEAD") return refuse(405, "only GET and HEAD are served");
    int hosts = 0;
    std::string host;
    for (const auto& [key, value] : request.headers)
        if (lower(key) == "host") {
            ++hosts;
            host = lower(value);
        }
    if (hosts != 1) return refuse(400, "a request needs one Host header");
    if (!names_the_viewer(host, config))
        return refuse(421, "Host '" + host + "' is not this viewer (open the address troupe-view printed)");
    // The WebSocket: its path (and what civetweb would route to it), or any request asking for an upgrade.
    const std::string* upgrade = find_header(request, "upgrade");
    const bool websocket = request.path == "/ws" || request.path.compare(0, 4, "/ws/") == 0 ||
                           (upgrade != nullptr && lower(*upgrade).find("websocket") != std::string::npos);
    if (!websocket) return {};
    if (const std::string* origin = find_header(request, "origin")) {
        // A browser always sends its page's origin with a WebSocket: it must be the page the viewer
        // served, the very host and port the browser reached it by (Host), so a page of another site,
        // or of another port of this machine, is refused.
        if (lower(*origin) != "http://" + host)
            return refuse(403, "a page of another origin ('" + *origin + "') may not open the viewer's WebSocket");
    }
    const std::string token = query_value(request.query, "token");
    return {200, "", !config.token.empty() && same_secret(token, config.token)};
}

}  // namespace troupe::view
