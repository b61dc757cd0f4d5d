// What a page may send troupe-view over its WebSocket, checked field by
// field before anything acts on it: a message of the wrong shape (not
// JSON, a field of the wrong type or out of range, an unknown command, a
// control without the run's token) is answered with an error to that page
// and counted, never thrown out of the web server.
//   view (the page's own): {"cmd":"hello"}, {"cmd":"select","robot":-1..}, {"cmd":"lasers","on":bool}
//   live controls:         pause, resume, {"cmd":"step","steps":1..}, end
//   replay controls:       play, pause, resume, step, {"cmd":"seek","step":int}, {"cmd":"speed","x":number}
#pragma once

#include "scene.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace troupe::view {

class Controls;

// The bounds of a page's messages (docs/VIEWER.md quotes them).
inline constexpr std::size_t kMaxPageMessageBytes = 4096;  // a page's messages are tens of bytes
inline constexpr std::int64_t kMaxSelectedRobot = 1 << 20;
inline constexpr std::int64_t kMaxStepsPerCommand = 1'000'000;
inline constexpr double kMinReplaySpeed = 0.01, kMaxReplaySpeed = 1e6;  // simulated seconds per wall second

// A field of a page's message that is not what the command takes.
struct PageMessageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct LiveCommand {
    enum class Kind { Pause, Resume, Step, End } kind = Kind::Pause;
    std::int32_t steps = 1;
};
// Throws PageMessageError for an unknown command or a bad field.
LiveCommand parse_live_command(const nlohmann::json& msg);

struct ReplayCommand {
    enum class Kind { Play, Pause, Step, Seek, Speed } kind = Kind::Pause;
    std::int64_t step = 0;  // Seek
    double speed = 1.0;     // Speed
};
ReplayCommand parse_replay_command(const nlohmann::json& msg);

// What one page asked for, kept by the web server per page.
struct PageView {
    FrameOptions options;
    bool hello = false;  // the page (re)started: send it the geometry and Util history again
};

struct PageReply {
    bool ok = true;
    bool control_refused = false;  // a control from a page without the token
    std::string error;             // why not, when !ok
    std::string cmd;               // the command, when it had one
};

// Applies one message of a page: to its view, or (may_control) to the controls.
PageReply apply_page_message(std::string_view text, PageView& view, bool may_control, Controls& controls);

// {"type":"error","cmd":...,"error":...}: what the page is told.
nlohmann::json error_json(const PageReply& reply);

}  // namespace troupe::view
