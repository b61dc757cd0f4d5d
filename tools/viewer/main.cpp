// troupe-view: watch a trial in the browser, live or from a recording, and
// render a recording to a still or a clip (docs/VIEWER.md).
//   troupe-view [--lcm-url URL] [--channel-prefix P] [--port N]     live: join a trial's LCM traffic
//   troupe-view --replay LOG [--speed X]                             replay a recorded trial, with a time slider
//   troupe-view render LOG --out trial.mp4|trial.gif|frame.png [--from S --to S --fps N --speed X]
//   troupe-view export LOG --out trial.lcmlog                        a recording as a plain LCM log (for lcm-logplayer)
// The address it prints carries the run's token: only a page opened from it
// may pause, step or end the trial (docs/VIEWER.md, "Who may do what").
// Exit status (docs/PROTOCOL.md): 0 when stopped by a signal after serving or
// when render wrote its file; 1 for any failure, each with a message (a log
// that cannot be read, a port in use, an error on any thread); 2 for a bad
// command line.
#include "cli_parse.hpp"
#include "channel_prefix.hpp"
#include "exit_status.hpp"
#include "live_source.hpp"
#include "log_index.hpp"
#include "render.hpp"
#include "replay_source.hpp"
#include "resim_playback.hpp"
#include "web_server.hpp"

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <malloc.h>
#include <thread>

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

// Runs body on a thread of its own; what it throws stops the viewer and is reported by report().
class Worker {
public:
    template <class F>
    explicit Worker(F body) : thread_([this, body] {
        try {
            body();
        } catch (const std::exception& e) {
            error_ = e.what();
            g_stop = true;
        } catch (...) {
            error_ = "an unknown error";
            g_stop = true;
        }
    }) {}
    ~Worker() {
        if (thread_.joinable()) {  // left by an exception: stop the body before the thread goes
            g_stop = true;
            thread_.join();
        }
    }
    Worker(const Worker&) = delete;
    Worker& operator=(const Worker&) = delete;
    // Joins; the error it ended with, "" when none.
    std::string join() {
        thread_.join();
        return error_;
    }

private:
    std::string error_;
    std::thread thread_;
};

// After serving: the counts of what was refused, then the status.
int finish(const troupe::view::WebServer& server, const std::string& error) {
    std::fprintf(stderr, "troupe-view: refused or ignored: %s\n", server.stats_line().c_str());
    if (error.empty()) return troupe::kExitOk;
    std::fprintf(stderr, "troupe-view: %s\n", error.c_str());
    return troupe::kExitFailure;
}

std::string page_dir() {
    const auto bin = std::filesystem::read_symlink("/proc/self/exe").parent_path();
    return (bin.parent_path() / "share" / "troupe" / "viewer").string();
}

}  // namespace

int main(int argc, char** argv) {
    using namespace troupe::view;
    CLI::App app{"troupe-view: a live viewer of a troupe trial in the browser, replay of a recorded one, and rendering to video"};
    std::string url, inspect_url, prefix = "TROUPE", replay;
    WebOptions web;
    double speed = 10.0;
    app.add_option("--lcm-url", url, "LCM URL of the trial to watch (default: LCM's own)");
    app.add_option("--inspect-url", inspect_url,
                   "When --lcm-url is the server's --monitor-url: the trial's own URL, joined only while a page shows a robot's readings or the lasers");
    app.add_option("--channel-prefix", prefix, "Channel prefix of the trial")->capture_default_str();
    std::string secret_file;
    app.add_option("--secret-file", secret_file, "Sign pause, step and end with the trial's secret (docs/PROTOCOL.md, \"Authentication\")");
    app.add_option("--port", web.port, "HTTP port of the page")->capture_default_str()->check(CLI::Range(1, 65535));
    app.add_option("--bind", web.bind, "Address to serve on (0.0.0.0: every interface)")->capture_default_str();
    app.add_option("--fps", web.fps, "Frames per second sent to each page")->capture_default_str()->check(CLI::Range(1.0, 120.0));
    app.add_option("--replay", replay, "Replay this recording (troupe-run --record: an LCM log or a compact .tlog; lcm-logger) instead of watching live")
        ->check(CLI::ExistingFile);
    app.add_option("--speed", speed, "Replay: simulated seconds per wall second")->capture_default_str()->check(CLI::PositiveNumber);

    auto* render_cmd = app.add_subcommand("render", "Draw a recorded trial to a PNG still, or an MP4 or GIF clip (headless)");
    std::string log_path;
    RenderOptions ro;
    render_cmd->add_option("log", log_path, "LCM log of the trial")->required()->check(CLI::ExistingFile);
    render_cmd->add_option("--out", ro.out, "trial.mp4, trial.gif or frame.png")->required();
    render_cmd->add_option("--from", ro.from_s, "Simulated time of the first frame (of the still), s")->capture_default_str();
    render_cmd->add_option("--to", ro.to_s, "Simulated time of the last frame, s (default: the end)");
    render_cmd->add_option("--fps", ro.fps, "Frames per second of the clip")->capture_default_str()->check(CLI::Range(1.0, 120.0));
    render_cmd->add_option("--speed", ro.speed, "Simulated seconds per second of the clip")->capture_default_str()->check(CLI::PositiveNumber);
    render_cmd->add_option("--width", ro.width_px, "Image width, pixels")->capture_default_str()->check(CLI::Range(64, 4096));
    auto* export_cmd = app.add_subcommand("export", "Write a recording (a compact .tlog, or an LCM log) as a plain LCM log, which lcm-logplayer plays");
    std::string export_in, export_out;
    export_cmd->add_option("log", export_in, "The recording")->required()->check(CLI::ExistingFile);
    export_cmd->add_option("--out", export_out, "The LCM log to write")->required();
    TROUPE_CLI_PARSE(app, argc, argv)
    if (const std::string why = troupe::channel_prefix_error(prefix); !why.empty()) {
        std::fprintf(stderr, "troupe-view: --channel-prefix: %s\n", why.c_str());
        return troupe::kExitUsage;
    }

    try {
        if (*export_cmd) {
            LogIndex log(export_in, prefix, nullptr, troupe::resimulator());
            log.export_lcmlog(export_out);
            return troupe::kExitOk;
        }
        if (*render_cmd) {
            LogIndex log(log_path, prefix, nullptr, troupe::resimulator());
            return render(log, prefix, ro);
        }
        // civetweb reads a WebSocket frame whole into one block before the viewer can refuse it. Blocks
        // of a MiB or more are mapped on their own, so the memory of a refused big message goes back to
        // the system when it is freed (glibc would keep one under 32 MiB in the reading thread's heap).
        mallopt(M_MMAP_THRESHOLD, 1 << 20);
        std::signal(SIGINT, on_signal);
        std::signal(SIGTERM, on_signal);
        web.document_root = page_dir();
        if (!std::filesystem::exists(std::filesystem::path(web.document_root) / "index.html")) {
            std::fprintf(stderr, "troupe-view: the page is missing (%s/index.html)\n", web.document_root.c_str());
            return troupe::kExitFailure;
        }
        Scene scene(prefix);
        std::mutex scene_mutex;
        web.token = make_token();
        if (!replay.empty()) {
            LogIndex log(replay, prefix, &g_stop, troupe::resimulator());
            ReplaySource source(log, scene, scene_mutex, speed);
            WebServer server(web, scene, scene_mutex, source, true);
            std::printf("troupe-view: replaying %s (steps %lld to %lld); open %s\n", replay.c_str(),
                        static_cast<long long>(log.first_step()), static_cast<long long>(log.last_step()), server.url().c_str());
            std::fflush(stdout);
            Worker clock([&] { source.run(g_stop); });
            server.run(g_stop);
            return finish(server, clock.join());
        }
        LiveSource source(url, inspect_url, prefix, scene, scene_mutex,
                          secret_file.empty() ? troupe::TrialSecret{} : troupe::TrialSecret::from_file(secret_file));
        WebServer server(web, scene, scene_mutex, source, false);
        std::printf("troupe-view: watching %s on %s; open %s\n", prefix.c_str(), url.empty() ? "LCM's default URL" : url.c_str(),
                    server.url().c_str());
        std::fflush(stdout);
        Worker lcm_thread([&] { source.run(g_stop); });
        server.run(g_stop);
        return finish(server, lcm_thread.join());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "troupe-view: %s\n", e.what());
        return troupe::kExitFailure;
    } catch (...) {
        std::fprintf(stderr, "troupe-view: an unknown error\n");
        return troupe::kExitFailure;
    }
}
