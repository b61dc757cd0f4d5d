// libFuzzer: what a page sends troupe-view over its WebSocket, through the
// function the web server calls (apply_page_message), against controls that
// take a command as the live viewer and the replay do (their own parse of
// it), with and without the run's token. Nothing may throw out of it.
#include "page_messages.hpp"
#include "web_server.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace {

struct LiveLike final : troupe::view::Controls {
    std::string command(const nlohmann::json& msg) override {
        const auto c = troupe::view::parse_live_command(msg);
        return c.steps >= 0 ? "" : "negative";
    }
};
struct ReplayLike final : troupe::view::Controls {
    std::string command(const nlohmann::json& msg) override {
        const auto c = troupe::view::parse_replay_command(msg);
        return c.speed > 0 ? "" : "not positive";
    }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    // The first byte: which controls, and whether the page has the token.
    const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
    LiveLike live;
    ReplayLike replay;
    troupe::view::Controls& controls = (data[0] & 1) ? static_cast<troupe::view::Controls&>(replay) : live;
    troupe::view::PageView view;
    const auto reply = troupe::view::apply_page_message(text, view, (data[0] & 2) != 0, controls);
    if (!reply.ok) (void)troupe::view::error_json(reply).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (view.options.selected < -1) __builtin_trap();  // a field out of its range got through
    return 0;
}
