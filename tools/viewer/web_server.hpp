// troupe-view's web side (civetweb): serves the page (static files from
// share/troupe/viewer) and one WebSocket, /ws, per open page. Every 1/fps
// seconds each page gets a frame of the Scene as JSON, built for what that
// page asked to see (GET /frame.json gives the same to a script); what a page sends (pause, seek, select a robot, ...) goes
// to the Controls, which act on the live trial or on the replay.
//
// Every request passes http_guard.hpp's check first (Host, Origin, the run's
// token); page_messages.hpp checks what a page sends. The number of pages,
// the size of a message and the time a request may take to arrive are
// bounded, and what is refused is counted (GET /stats.json).
#pragma once

#include "http_guard.hpp"
#include "page_messages.hpp"
#include "scene.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

struct mg_context;
struct mg_connection;

namespace troupe::view {

// What the page's buttons do. Live: supervisor messages to the server;
// replay: the replay clock. Called on a web thread.
class Controls {
public:
    virtual ~Controls() = default;
    // cmd is a page's message, e.g. {"cmd": "pause"}; returns "" when done, else why not.
    // Throws PageMessageError for an unknown command or a field of the wrong type or range.
    virtual std::string command(const nlohmann::json& cmd) = 0;
    // Extra keys for each frame (the replay's clock and range).
    virtual nlohmann::json frame_extra() const { return nullptr; }
    // Whether some page shows a robot's readings or the lasers (so the robots' own traffic is needed).
    virtual void want_detail(bool) {}
};

// The bounds of the web side (docs/VIEWER.md quotes them).
inline constexpr int kMaxPages = 16;            // open WebSockets without the token; one more is refused with 503
inline constexpr int kMaxControlPages = 4;      // open WebSockets with the token, counted apart: watchers cannot take their places
inline constexpr int kSpareWebThreads = 48;     // civetweb threads beyond the pages', for plain HTTP (a page holds one)
inline constexpr int kRequestTimeoutMs = 3000;  // a request's headers must arrive within this

struct WebOptions {
    std::string document_root;  // the page's files
    std::string bind = "127.0.0.1";
    int port = 8080;
    double fps = 30.0;          // frames per second sent to each page
    std::string token;          // the run's token (make_token); "" makes every page read-only
};

class WebServer {
public:
    // scene is read under scene_mutex; throws std::runtime_error when the port cannot be opened.
    WebServer(WebOptions options, Scene& scene, std::mutex& scene_mutex, Controls& controls, bool replay);
    ~WebServer();
    WebServer(const WebServer&) = delete;
    WebServer& operator=(const WebServer&) = delete;

    // Sends frames until stop is set.
    void run(const std::atomic<bool>& stop);
    // The page's address with the run's token: the one to open to control the trial.
    std::string url() const;
    int pages() const;
    // {"pages": n, "max_pages": ..., "refused_requests": ..., ...}: GET /stats.json.
    nlohmann::json stats_json() const;
    // One line of the counts, for the end of the run.
    std::string stats_line() const;

    // civetweb's callbacks (public for the C trampolines).
    int on_begin_request(mg_connection* conn);
    int on_connect(const mg_connection* conn);
    void on_ready(mg_connection* conn);
    // Returns false to close the page's connection.
    bool on_data(mg_connection* conn, int bits, const char* data, std::size_t size);
    void on_close(const mg_connection* conn);
    // GET /frame.json: the geometry and the latest frame, for scripts (and tests) that do not speak WebSocket.
    int on_frame_request(mg_connection* conn);
    int on_stats_request(mg_connection* conn);

private:
    struct Page {
        PageView view;
        bool may_control = false;
        std::int64_t geometry_trial = -1;  // the trial whose geometry the page last got
        bool needs_util = true;
        bool stalled = false;  // a frame could not be written: it gets no more
    };
    bool send(mg_connection* conn, const std::string& text);  // false: not written (closed, or not read within the timeout)
    // Sends a close frame with status and reason.
    void close_page(mg_connection* conn, int status, const std::string& reason);
    GuardVerdict verdict(const mg_connection* conn) const;
    // Whether a page of this kind (with the token or not) has a place left; under pages_mutex_.
    bool page_place_left(bool may_control) const;

    WebOptions opt_;
    GuardConfig guard_;
    Scene& scene_;
    std::mutex& scene_mutex_;
    Controls& controls_;
    bool replay_;
    mg_context* ctx_ = nullptr;
    mutable std::mutex pages_mutex_;
    std::map<mg_connection*, Page> pages_;             // keyed by connection; never iterated for anything that shapes a trial
    std::map<const mg_connection*, bool> opening_;     // handshakes accepted, not yet ready: may_control
    std::atomic<std::uint64_t> refused_requests_{0};   // a bad Host, a foreign Origin, a method not served
    std::atomic<std::uint64_t> refused_pages_{0};      // past kMaxPages
    std::atomic<std::uint64_t> bad_messages_{0};       // not JSON, a bad field, an unknown command
    std::atomic<std::uint64_t> refused_controls_{0};   // a control from a page without the token
    std::atomic<std::uint64_t> oversized_messages_{0}; // over kMaxPageMessageBytes: the page was closed
    std::atomic<std::uint64_t> stalled_pages_{0};      // pages that stopped reading their frames
};

}  // namespace troupe::view
