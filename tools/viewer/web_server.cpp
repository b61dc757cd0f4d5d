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

int on_connect_c(const mg_connection*, void*) { return 0; }  // accept every page
void on_ready_c(mg_connection* conn, void* self) { static_cast<WebServer*>(self)->on_ready(conn); }
int on_data_c(mg_connection* conn, int bits, char* data, std::size_t size, void* self) {
    const int opcode = bits & 0x0F;
    if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
    if (opcode == MG_WEBSOCKET_OPCODE_TEXT) static_cast<WebServer*>(self)->on_message(conn, data, size);
    return 1;
}
void on_close_c(const mg_connection* conn, void* self) { static_cast<WebServer*>(self)->on_close(conn); }
int on_frame_request_c(mg_connection* conn, void* self) { return static_cast<WebServer*>(self)->on_frame_request(conn); }

}  // namespace

WebServer::WebServer(WebOptions options, Scene& scene, std::mutex& scene_mutex, Controls& controls, bool replay)
    : opt_(std::move(options)), scene_(scene), scene_mutex_(scene_mutex), controls_(controls), replay_(replay) {
    mg_init_library(0);
    const std::string ports = opt_.bind + ":" + std::to_string(opt_.port);
    const char* config[] = {"document_root", opt_.document_root.c_str(), "listening_ports", ports.c_str(),
                            "num_threads", "8", "enable_directory_listing", "no", nullptr};
    mg_callbacks callbacks{};
    ctx_ = mg_start(&callbacks, this, config);
    if (ctx_ == nullptr) throw std::runtime_error("cannot serve on " + ports + " (is the port in use?)");
    mg_set_websocket_handler(ctx_, "/ws", on_connect_c, on_ready_c, on_data_c, on_close_c, this);
    mg_set_request_handler(ctx_, "/frame.json", on_frame_request_c, this);
}

int WebServer::on_frame_request(mg_connection* conn) {
    nlohmann::json frame;
    {
        const nlohmann::json extra = controls_.frame_extra();
        std::lock_guard<std::mutex> lock(scene_mutex_);
        frame = {{"geometry", scene_.geometry_json()}, {"frame", scene_.frame_json({}, replay_)}};
        if (!extra.is_null()) frame["frame"]["clock"] = extra;
    }
    const std::string body = to_text(frame);
    mg_printf(conn, "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: %zu\r\nCache-Control: no-store\r\n\r\n",
              body.size());
    mg_write(conn, body.data(), body.size());
    return 200;
}

WebServer::~WebServer() {
    if (ctx_ != nullptr) mg_stop(ctx_);
    mg_exit_library();
}

std::string WebServer::url() const { return "http://" + opt_.bind + ":" + std::to_string(opt_.port) + "/"; }

int WebServer::pages() const {
    std::lock_guard<std::mutex> lock(pages_mutex_);
    return static_cast<int>(pages_.size());
}

void WebServer::send(mg_connection* conn, const std::string& text) {
    mg_lock_connection(conn);
    mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
    mg_unlock_connection(conn);
}

void WebServer::on_ready(mg_connection* conn) {
    std::lock_guard<std::mutex> lock(pages_mutex_);
    pages_[conn] = Page{};
}

void WebServer::on_close(const mg_connection* conn) {
    std::lock_guard<std::mutex> lock(pages_mutex_);
    pages_.erase(const_cast<mg_connection*>(conn));
}

void WebServer::on_message(mg_connection* conn, const char* data, std::size_t size) {
    const nlohmann::json msg = nlohmann::json::parse(std::string(data, size), nullptr, false);
    if (msg.is_discarded() || !msg.is_object() || !msg.contains("cmd") || !msg["cmd"].is_string()) return;
    const std::string cmd = msg["cmd"];
    {
        // What this page shows is the page's own business.
        std::lock_guard<std::mutex> lock(pages_mutex_);
        const auto it = pages_.find(conn);
        if (it == pages_.end()) return;
        if (cmd == "select") {
            it->second.options.selected = msg.value("robot", -1);
            return;
        }
        if (cmd == "lasers") {
            it->second.options.lasers = msg.value("on", false);
            return;
        }
        if (cmd == "hello") {
            it->second.geometry_trial = -1;
            it->second.needs_util = true;
            return;
        }
    }
    controls_.command(msg);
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
            for (const auto& [conn, page] : pages_) detail = detail || page.options.selected >= 0 || page.options.lasers;
            controls_.want_detail(detail);
            if (pages_.empty()) continue;
            const nlohmann::json extra = controls_.frame_extra();
            std::lock_guard<std::mutex> scene_lock(scene_mutex_);
            for (auto& [conn, page] : pages_) {
                if (scene_.has_geometry() && page.geometry_trial != scene_.trial_id()) {
                    out.emplace_back(conn, to_text(scene_.geometry_json()));
                    page.geometry_trial = scene_.trial_id();
                    page.needs_util = true;
                }
                if (page.needs_util && scene_.has_snapshot()) {
                    out.emplace_back(conn, to_text(scene_.util_json()));
                    page.needs_util = false;
                }
                nlohmann::json frame = scene_.frame_json(page.options, replay_);
                if (!extra.is_null()) frame["clock"] = extra;
                out.emplace_back(conn, to_text(frame));
            }
        }
        // Sent outside the scene's lock (a slow page must not hold up the LCM side), but under the
        // pages' lock, so that a page closing meanwhile is not written to after civetweb freed it.
        std::lock_guard<std::mutex> lock(pages_mutex_);
        for (const auto& [conn, text] : out)
            if (pages_.count(conn) > 0) send(conn, text);
    }
}

}  // namespace troupe::view
