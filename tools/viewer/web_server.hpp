// troupe-view's web side (civetweb): serves the page (static files from
// share/troupe/viewer) and one WebSocket, /ws, per open page. Every 1/fps
// seconds each page gets a frame of the Scene as JSON, built for what that
// page asked to see (GET /frame.json gives the same to a script); what a page sends (pause, seek, select a robot, ...) goes
// to the Controls, which act on the live trial or on the replay.
#pragma once

#include "scene.hpp"

#include <atomic>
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
    // cmd is the page's message, e.g. {"cmd": "pause"}; returns false for one it does not know.
    virtual bool command(const nlohmann::json& cmd) = 0;
    // Extra keys for each frame (the replay's clock and range).
    virtual nlohmann::json frame_extra() const { return nullptr; }
    // Whether some page shows a robot's readings or the lasers (so the robots' own traffic is needed).
    virtual void want_detail(bool) {}
};

struct WebOptions {
    std::string document_root;  // the page's files
    std::string bind = "127.0.0.1";
    int port = 8080;
    double fps = 30.0;          // frames per second sent to each page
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
    std::string url() const;
    int pages() const;

    // civetweb's callbacks (public for the C trampolines).
    void on_ready(mg_connection* conn);
    void on_message(mg_connection* conn, const char* data, std::size_t size);
    void on_close(const mg_connection* conn);
    // GET /frame.json: the geometry and the latest frame, for scripts (and tests) that do not speak WebSocket.
    int on_frame_request(mg_connection* conn);

private:
    struct Page {
        FrameOptions options;
        std::int64_t geometry_trial = -1;  // the trial whose geometry the page last got
        bool needs_util = true;
    };
    void send(mg_connection* conn, const std::string& text);

    WebOptions opt_;
    Scene& scene_;
    std::mutex& scene_mutex_;
    Controls& controls_;
    bool replay_;
    mg_context* ctx_ = nullptr;
    mutable std::mutex pages_mutex_;
    std::map<mg_connection*, Page> pages_;  // keyed by connection; never iterated for anything that shapes a trial
};

}  // namespace troupe::view
