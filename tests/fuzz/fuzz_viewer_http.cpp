// libFuzzer: troupe-view's check of an HTTP request (Host, Origin, the run's
// token; tools/viewer/http_guard.hpp). Input: lines; the first is the
// method, the second the path, the third the query, then "name: value"
// headers. A request that names no viewer must never be let in, and none
// without the token may control.
#include "http_guard.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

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
            if (host->find("8080") == std::string::npos && config.port != 80) __builtin_trap();  // another port
        } else if (v.may_control || v.reason.empty()) {
            __builtin_trap();
        }
        if (v.may_control && troupe::view::query_value(request.query, "token") != config.token) __builtin_trap();
    }
    return 0;
}
