#include "web_server.hpp"

#include <civetweb.h>

#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace troupe::view {

namespace {

// Names come off the wire: a byte that is not UTF-8 is replaced, not thrown on.
std::string to_text(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

// The trampolines: nothing thrown may cross into civetweb's C.
int on_begin_request_c(mg_connection* conn) {
    auto* self = static_cast<WebServer*>(mg_get_request_info(conn)->user_data);
    try {
        return self->on_begin_request(conn);
    } catch (const std::exception& e) {
        mg_send_http_error(conn, 500, "%s", e.what());
        return 500;
    }
}
int on_connect_c(const mg_connection* conn, void* self) {
    try {
        return static_cast<WebServer*>(self)->on_connect(conn);
    } catch (const std::exception&) {
        return 1;  // refused
    }
}
void on_ready_c(mg_connection* conn, void* self) {
    try {
        static_cast<WebServer*>(self)->on_ready(conn);
    } catch (const std::exception&) {}
}
int on_data_c(mg_connection* conn, int bits, char* data, std::size_t size, void* self) {
    try {
        return static_cast<WebServer*>(self)->on_data(conn, bits, data, size) ? 1 : 0;
    } catch (const std::exception&) {
        return 0;  // close this page
    }
}
void on_close_c(const mg_connection* conn, void* self) { static_cast<WebServer*>(self)->on_close(conn); }
int on_frame_request_c(mg_connection* conn, void* self) {
    try {
        return static_cast<WebServer*>(self)->on_frame_request(conn);
    } catch (const std::exception& e) {
        mg_send_http_error(conn, 500, "%s", e.what());
        return 500;
    }
}
int on_stats_request_c(mg_connection* conn, void* self) { return static_cast<WebServer*>(self)->on_stats_request(conn); }

void send_json(mg_connection* conn, const std::string& body) {
    mg_printf(conn, "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: %zu\r\nCache-Control: no-store\r\n\r\n",
              body.size());
    mg_write(conn, body.data(), body.size());
}

void send_refusal(mg_connection* conn, int status, const std::string& reason) {
    const std::string body = "troupe-view: " + reason + "\n";
    mg_printf(conn, "HTTP/1.1 %d %s\r\nContent-Type: text/plain; charset=utf-8\r\nContent-Length: %zu\r\nConnection: close\r\n\r\n",
              status, mg_get_response_code_text(conn, status), body.size());
    mg_write(conn, body.data(), body.size());
}

std::string host_for_url(const std::string& bind) {
    if (bind == "0.0.0.0") return "127.0.0.1";
    if (bind == "::" || bind == "[::]") return "[::1]";
    if (bind.find(':') != std::string::npos && bind.front() != '[') return "[" + bind + "]";
    return bind;
}

}  // namespace

WebServer::WebServer(WebOptions options, Scene& scene, std::mutex& scene_mutex, Controls& controls, bool replay)
    : opt_(std::move(options)), guard_{opt_.bind, opt_.port, opt_.token}, scene_(scene), scene_mutex_(scene_mutex),
      controls_(controls), replay_(replay) {
    mg_init_library(0);
    const std::string ports = opt_.bind + ":" + std::to_string(opt_.port);
    // A page holds a civetweb thread while it is open: the spare ones serve plain HTTP past kMaxPages
    // pages; a request whose headers are not in after kRequestTimeoutMs frees its thread.
    const std::string threads = std::to_string(kMaxPages + kMaxControlPages + kSpareWebThreads), timeout = std::to_string(kRequestTimeoutMs);
    const char* config[] = {"document_root", opt_.document_root.c_str(), "listening_ports", ports.c_str(),
                            "num_threads", threads.c_str(), "request_timeout_ms", timeout.c_str(),
                            "enable_directory_listing", "no", nullptr};
    mg_callbacks callbacks{};
    callbacks.begin_request = on_begin_request_c;
    ctx_ = mg_start(&callbacks, this, config);
    if (ctx_ == nullptr) throw std::runtime_error("cannot serve on " + ports + " (is the port in use?)");
    mg_set_websocket_handler(ctx_, "/ws", on_connect_c, on_ready_c, on_data_c, on_close_c, this);
    mg_set_request_handler(ctx_, "/frame.json", on_frame_request_c, this);
    mg_set_request_handler(ctx_, "/stats.json", on_stats_request_c, this);
}

GuardVerdict WebServer::verdict(const mg_connection* conn) const {
    const mg_request_info* info = mg_get_request_info(conn);
    HttpRequest request;
    request.method = info->request_method != nullptr ? info->request_method : "";
    request.path = info->local_uri != nullptr ? info->local_uri : "";
    request.query = info->query_string != nullptr ? info->query_string : "";
    for (int i = 0; i < info->num_headers && i < MG_MAX_HEADERS; ++i)
        request.headers.emplace_back(info->http_headers[i].name != nullptr ? info->http_headers[i].name : "",
                                     info->http_headers[i].value != nullptr ? info->http_headers[i].value : "");
    return check_request(request, guard_);
}

int WebServer::on_begin_request(mg_connection* conn) {
    const GuardVerdict v = verdict(conn);
    if (v.status != 200) {
        ++refused_requests_;
        send_refusal(conn, v.status, v.reason);
        return v.status;
    }
    const char* path = mg_get_request_info(conn)->local_uri;
    if (path != nullptr && std::string(path) == "/ws") {
        std::lock_guard<std::mutex> lock(pages_mutex_);
        if (!page_place_left(v.may_control)) {
            ++refused_pages_;
            send_refusal(conn, 503, "at most " + std::to_string(v.may_control ? kMaxControlPages : kMaxPages) +
                                        (v.may_control ? " pages with the token" : " pages without the token") +
                                        " are served at once; close one");
            return 503;
        }
    }
    return 0;  // civetweb serves it
}

bool WebServer::page_place_left(bool may_control) const {
    // Pages that hold the token have places of their own, so that watchers (who need no token, and
    // may hold a place by not reading) can never lock out the person who started the viewer.
    int open = 0;
    for (const auto& [conn, page] : pages_) open += page.may_control == may_control ? 1 : 0;
    for (const auto& [conn, control] : opening_) open += control == may_control ? 1 : 0;
    return open < (may_control ? kMaxControlPages : kMaxPages);
}

int WebServer::on_connect(const mg_connection* conn) {
    const GuardVerdict v = verdict(conn);  // passed in on_begin_request; here for may_control
    std::lock_guard<std::mutex> lock(pages_mutex_);
    if (v.status != 200 || !page_place_left(v.may_control)) {
        ++refused_pages_;
        return 1;  // a race with another page for the last place
    }
    opening_[conn] = v.may_control;
    return 0;
}

int WebServer::on_frame_request(mg_connection* conn) {
    nlohmann::json frame;
    {
        const nlohmann::json extra = controls_.frame_extra();
        std::lock_guard<std::mutex> lock(scene_mutex_);
        frame = {{"geometry", scene_.geometry_json()}, {"frame", scene_.frame_json({}, replay_)}};
        if (!extra.is_null()) frame["frame"]["clock"] = extra;
    }
    send_json(conn, to_text(frame));
    return 200;
}

int WebServer::on_stats_request(mg_connection* conn) {
    send_json(conn, to_text(stats_json()));
    return 200;
}

nlohmann::json WebServer::stats_json() const {
    std::uint64_t ignored = 0;
    {
        std::lock_guard<std::mutex> lock(scene_mutex_);
        ignored = scene_.ignored_robot_messages();
    }
    int pages = 0, control_pages = 0;  // counted together, under one hold of the pages' lock
    {
        std::lock_guard<std::mutex> lock(pages_mutex_);
        pages = static_cast<int>(pages_.size());
        for (const auto& [conn, page] : pages_) control_pages += page.may_control ? 1 : 0;
    }
    return {{"pages", pages},
            {"control_pages", control_pages},
            {"max_pages", kMaxPages},
            {"max_control_pages", kMaxControlPages},
            {"refused_requests", refused_requests_.load()},
            {"refused_pages", refused_pages_.load()},
            {"bad_messages", bad_messages_.load()},
            {"refused_controls", refused_controls_.load()},
            {"oversized_messages", oversized_messages_.load()},
            {"stalled_pages", stalled_pages_.load()},
            {"ignored_robot_messages", ignored}};
}

std::string WebServer::stats_line() const {
    const nlohmann::json s = stats_json();
    std::string line;
    for (const char* key : {"refused_requests", "refused_pages", "bad_messages", "refused_controls", "oversized_messages",
                            "stalled_pages", "ignored_robot_messages"})
        line += (line.empty() ? "" : ", ") + std::string(key) + " " + s[key].dump();
    return line;
}

WebServer::~WebServer() {
    if (ctx_ != nullptr) mg_stop(ctx_);
    mg_exit_library();
}

std::string WebServer::url() const {
    return "http://" + host_for_url(opt_.bind) + ":" + std::to_string(opt_.port) + "/" +
           (opt_.token.empty() ? "" : "?token=" + opt_.token);
}

int WebServer::pages() const {
    std::lock_guard<std::mutex> lock(pages_mutex_);
    return static_cast<int>(pages_.size());
}

bool WebServer::send(mg_connection* conn, const std::string& text) {
    mg_lock_connection(conn);
    const int sent = mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
    mg_unlock_connection(conn);
    return sent > 0;
}

void WebServer::close_page(mg_connection* conn, int status, const std::string& reason) {
    std::string payload = {static_cast<char>((status >> 8) & 0xFF), static_cast<char>(status & 0xFF)};
    payload += reason.substr(0, 120);  // a control frame carries at most 125 bytes
    mg_lock_connection(conn);
    mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE, payload.data(), payload.size());
    mg_unlock_connection(conn);
}

void WebServer::on_ready(mg_connection* conn) {
    std::lock_guard<std::mutex> lock(pages_mutex_);
    const auto it = opening_.find(conn);
    Page page;
    page.may_control = it != opening_.end() && it->second;
    if (it != opening_.end()) opening_.erase(it);
    pages_[conn] = page;
}

void WebServer::on_close(const mg_connection* conn) {
    std::lock_guard<std::mutex> lock(pages_mutex_);
    opening_.erase(conn);
    pages_.erase(const_cast<mg_connection*>(conn));
}

bool WebServer::on_data(mg_connection* conn, int bits, const char* data, std::size_t size) {
    const int opcode = bits & 0x0F;
    if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) {
        // Answered at once (its status echoed), so the page's side closes now and its thread is free.
        close_page(conn, size >= 2 ? (static_cast<unsigned char>(data[0]) << 8 | static_cast<unsigned char>(data[1])) : 1000, "");
        return false;
    }
    if (opcode == MG_WEBSOCKET_OPCODE_PING || opcode == MG_WEBSOCKET_OPCODE_PONG) return true;
    if (size > kMaxPageMessageBytes) {
        // civetweb has read the whole frame already; closing the page frees it, and its sender must open a new page.
        ++oversized_messages_;
        close_page(conn, 1009, "message over " + std::to_string(kMaxPageMessageBytes) + " bytes");
        return false;
    }
    PageReply reply;
    const bool whole_text = opcode == MG_WEBSOCKET_OPCODE_TEXT && (bits & 0x80) != 0;
    if (!whole_text) {
        reply.ok = false;
        reply.error = "a message is one text frame of JSON";
    } else {
        Page page;
        {
            std::lock_guard<std::mutex> lock(pages_mutex_);
            const auto it = pages_.find(conn);
            if (it == pages_.end()) return false;
            page = it->second;
        }
        page.view.hello = false;
        reply = apply_page_message(std::string_view(data, size), page.view, page.may_control, controls_);
        // What this page shows is the page's own business.
        std::lock_guard<std::mutex> lock(pages_mutex_);
        const auto it = pages_.find(conn);
        if (it == pages_.end()) return false;
        it->second.view.options = page.view.options;
        if (page.view.hello) {
            it->second.geometry_trial = -1;
            it->second.needs_util = true;
        }
    }
    if (!reply.ok) {
        ++(reply.control_refused ? refused_controls_ : bad_messages_);
        send(conn, to_text(error_json(reply)));
    }
    return true;
}

void WebServer::run(const std::atomic<bool>& stop) {
    using Clock = std::chrono::steady_clock;
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / opt_.fps));
    auto next = Clock::now();
    std::vector<std::pair<mg_connection*, std::string>> out;
    while (!stop) {
        next += period;
        std::this_thread::sleep_until(next);
        if (Clock::now() > next + 10 * period) next = Clock::now();  // do not race to catch up after a stall
        out.clear();
        {
            std::lock_guard<std::mutex> pages_lock(pages_mutex_);
            bool detail = false;
            for (const auto& [conn, page] : pages_) detail = detail || page.view.options.selected >= 0 || page.view.options.lasers;
            controls_.want_detail(detail);
            if (pages_.empty()) continue;
            const nlohmann::json extra = controls_.frame_extra();
            std::lock_guard<std::mutex> scene_lock(scene_mutex_);
            for (auto& [conn, page] : pages_) {
                if (page.stalled) continue;
                if (scene_.has_geometry() && page.geometry_trial != scene_.trial_id()) {
                    out.emplace_back(conn, to_text(scene_.geometry_json()));
                    page.geometry_trial = scene_.trial_id();
                    page.needs_util = true;
                }
                if (page.needs_util && scene_.has_snapshot()) {
                    out.emplace_back(conn, to_text(scene_.util_json()));
                    page.needs_util = false;
                }
                nlohmann::json frame = scene_.frame_json(page.view.options, replay_);
                if (!extra.is_null()) frame["clock"] = extra;
                out.emplace_back(conn, to_text(frame));
            }
        }
        // Sent outside the scene's lock (a slow page must not hold up the LCM side), but under the
        // pages' lock, so that a page closing meanwhile is not written to after civetweb freed it.
        std::lock_guard<std::mutex> lock(pages_mutex_);
        for (const auto& [conn, text] : out)
            if (const auto it = pages_.find(conn); it != pages_.end() && !it->second.stalled && !send(conn, text)) {
                // A page that does not read blocks a write for civetweb's timeout: it gets no more frames.
                it->second.stalled = true;
                ++stalled_pages_;
            }
    }
}

}  // namespace troupe::view
