#include "page_messages.hpp"

#include "web_server.hpp"

#include <cmath>

namespace troupe::view {

namespace {

using nlohmann::json;

std::string cmd_of(const json& msg) { return msg.at("cmd").get<std::string>(); }

std::int64_t int_field(const json& msg, const char* key, std::int64_t lo, std::int64_t hi, std::int64_t fallback) {
    const auto it = msg.find(key);
    if (it == msg.end()) return fallback;
    bool in_range = false;
    std::int64_t v = 0;
    if (it->is_number_unsigned()) {
        const auto u = it->get<std::uint64_t>();
        in_range = u <= static_cast<std::uint64_t>(hi) && static_cast<std::int64_t>(u) >= lo;
        v = static_cast<std::int64_t>(u);
    } else if (it->is_number_integer()) {
        v = it->get<std::int64_t>();
        in_range = v >= lo && v <= hi;
    } else {
        throw PageMessageError(std::string("'") + key + "' must be an integer");
    }
    if (!in_range)
        throw PageMessageError(std::string("'") + key + "' must be from " + std::to_string(lo) + " to " + std::to_string(hi));
    return v;
}

double number_field(const json& msg, const char* key, double lo, double hi) {
    const auto it = msg.find(key);
    if (it == msg.end()) throw PageMessageError(std::string("'") + key + "' is missing");
    if (!it->is_number()) throw PageMessageError(std::string("'") + key + "' must be a number");
    const double v = it->get<double>();
    if (!std::isfinite(v) || v < lo || v > hi)
        throw PageMessageError(std::string("'") + key + "' must be from " + json(lo).dump() + " to " + json(hi).dump());
    return v;
}

bool bool_field(const json& msg, const char* key) {
    const auto it = msg.find(key);
    if (it == msg.end() || !it->is_boolean()) throw PageMessageError(std::string("'") + key + "' must be true or false");
    return it->get<bool>();
}

[[noreturn]] void unknown(const std::string& cmd, const char* mode) {
    throw PageMessageError("unknown command '" + cmd + "' (" + mode + ")");
}

}  // namespace

LiveCommand parse_live_command(const json& msg) {
    using K = LiveCommand::Kind;
    const std::string cmd = cmd_of(msg);
    if (cmd == "pause") return {K::Pause, 0};
    if (cmd == "resume") return {K::Resume, 0};
    if (cmd == "end") return {K::End, 0};
    if (cmd == "step") return {K::Step, static_cast<std::int32_t>(int_field(msg, "steps", 1, kMaxStepsPerCommand, 1))};
    unknown(cmd, "live: pause, resume, step, end");
}

ReplayCommand parse_replay_command(const json& msg) {
    using K = ReplayCommand::Kind;
    const std::string cmd = cmd_of(msg);
    if (cmd == "play" || cmd == "resume") return {K::Play};
    if (cmd == "pause") return {K::Pause};
    if (cmd == "step") return {K::Step};
    if (cmd == "seek") {
        ReplayCommand c{K::Seek};
        if (!msg.contains("step")) throw PageMessageError("'step' is missing");
        c.step = int_field(msg, "step", INT64_MIN, INT64_MAX, 0);
        return c;
    }
    if (cmd == "speed") {
        ReplayCommand c{K::Speed};
        c.speed = number_field(msg, "x", kMinReplaySpeed, kMaxReplaySpeed);
        return c;
    }
    unknown(cmd, "replay: play, pause, step, seek, speed");
}

PageReply apply_page_message(std::string_view text, PageView& view, bool may_control, Controls& controls) {
    PageReply reply;
    auto fail = [&](std::string why) {
        reply.ok = false;
        reply.error = std::move(why);
        return reply;
    };
    if (text.size() > kMaxPageMessageBytes) return fail("a message is at most " + std::to_string(kMaxPageMessageBytes) + " bytes");
    const json msg = json::parse(text.begin(), text.end(), nullptr, false);
    if (msg.is_discarded()) return fail("not JSON");
    if (!msg.is_object()) return fail("a message is a JSON object");
    const auto cmd = msg.find("cmd");
    if (cmd == msg.end() || !cmd->is_string()) return fail("a message needs \"cmd\", a string");
    reply.cmd = cmd->get<std::string>();
    try {
        if (reply.cmd == "hello") {
            view.hello = true;
            return reply;
        }
        if (reply.cmd == "select") {
            // -1 (none) when absent; a robot's index otherwise (one the trial has not is shown as none).
            view.options.selected = static_cast<int>(int_field(msg, "robot", -1, kMaxSelectedRobot, -1));
            return reply;
        }
        if (reply.cmd == "lasers") {
            view.options.lasers = bool_field(msg, "on");
            return reply;
        }
        if (!may_control) {
            reply.control_refused = true;
            return fail("'" + reply.cmd + "' needs the page's token: open the address troupe-view printed");
        }
        if (const std::string why = controls.command(msg); !why.empty()) return fail(why);
        return reply;
    } catch (const PageMessageError& e) {
        return fail(e.what());
    } catch (const json::exception& e) {  // a check missed: still the page's error, not the viewer's end
        return fail(std::string("bad message: ") + e.what());
    }
}

json error_json(const PageReply& reply) {
    return {{"type", "error"}, {"cmd", reply.cmd}, {"error", reply.error}};
}

}  // namespace troupe::view
