// Who may do what on troupe-view's HTTP port: a pure check of one request
// (its method, path, query and headers), with no network in it, so that
// the web server, the unit tests and a fuzzer run the same code.
//   - Every request must name the viewer itself in Host (the bind address,
//     localhost, 127.0.0.1 or [::1], with the port): a page on another name
//     that resolves here (DNS rebinding) gets nothing.
//   - A WebSocket (/ws) from a page of another origin is refused.
//   - Pause, step, end, seek, ... are taken only from a WebSocket whose URL
//     carried the run's token (?token=, the one in the address troupe-view
//     prints); without it a page may still watch.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace troupe::view {

// The run's token: 32 hex digits from the OS's random source (getrandom). Throws std::runtime_error when there is none.
std::string make_token();
// a == b, in a time that depends on their lengths only (a token is not guessed byte by byte).
bool same_secret(std::string_view a, std::string_view b);

struct GuardConfig {
    std::string bind = "127.0.0.1";  // what troupe-view listens on
    int port = 8080;
    std::string token;               // the run's token
};

struct HttpRequest {
    std::string method;  // "GET"
    std::string path;    // "/ws", without the query
    std::string query;   // "token=...", without the '?'
    std::vector<std::pair<std::string, std::string>> headers;  // as sent; names compared without case
};

struct GuardVerdict {
    int status = 200;          // 200: go on; else the HTTP status to refuse with (400, 403, 405, 421)
    std::string reason;        // why refused, for the response's body and the log
    bool may_control = false;  // a WebSocket that may pause, step, end, seek ...
};

GuardVerdict check_request(const HttpRequest& request, const GuardConfig& config);

// The value of header name (case-insensitive), or nullptr when absent.
const std::string* find_header(const HttpRequest& request, std::string_view name);
// The value of key in a query string ("a=1&token=x"), "" when absent; no percent-decoding (a token is hex).
std::string query_value(std::string_view query, std::string_view key);

}  // namespace troupe::view
