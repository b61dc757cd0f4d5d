// libFuzzer: troupe-view's check of an HTTP request (Host, Origin, the run's
// token; tools/viewer/http_guard.hpp). Input: lines; the first is the
// method, the second the path, the third the query, then "name: value"
// headers. A request that names no viewer must never be let in (another port
// only with a loopback name), and none without the token may control.
#include "http_guard.hpp"

#include <cctype>
#include <cstddef>
#include <cstdint>
#include <string>

namespace {

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// "localhost", "127.0.0.1" or "[::1]", alone or with a ":port".
bool loopback_name(const std::string& host) {
    for (const std::string name : {"localhost", "127.0.0.1", "[::1]"})
        if (host.compare(0, name.size(), name) == 0 && (host.size() == name.size() || host[name.size()] == ':')) return true;
    return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string input(reinterpret_cast<const char*>(data), size);
    troupe::view::HttpRequest request;
    std::size_t at = 0;
    for (int field = 0; at <= input.size(); ++field) {
        const std::size_t end = std::min(input.find('\n', at), input.size());
        const std::string line = input.substr(at, end - at);
        at = end + 1;
        if (field == 0) request.method = line;
        else if (field == 1) request.path = line;
        else if (field == 2) request.query = line;
        else {
            const std::size_t colon = line.find(':');
            request.headers.emplace_back(line.substr(0, colon),
                                         colon == std::string::npos ? "" : line.substr(std::min(colon + 2, line.size())));
        }
    }
    for (const char* bind : {"127.0.0.1", "0.0.0.0", "::1"}) {
        const troupe::view::GuardConfig config{bind, 8080, "0123456789abcdef0123456789abcdef"};
        const auto v = troupe::view::check_request(request, config);
        if (v.status == 200) {
            const std::string* host = troupe::view::find_header(request, "host");
            if (host == nullptr) __builtin_trap();  // let in without a Host
            // Another port only with a loopback name (a forwarded port).
            if (host->find("8080") == std::string::npos && !loopback_name(lower(*host))) __builtin_trap();
            // A WebSocket's Origin, where a browser sent one, is the very Host.
            const std::string* origin = troupe::view::find_header(request, "origin");
            if (v.may_control && origin != nullptr && lower(*origin) != "http://" + lower(*host)) __builtin_trap();
        } else if (v.may_control || v.reason.empty()) {
            __builtin_trap();
        }
        if (v.may_control && troupe::view::query_value(request.query, "token") != config.token) __builtin_trap();
    }
    return 0;
}
