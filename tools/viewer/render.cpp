#include "render.hpp"

#include "exit_status.hpp"
#include "frame_painter.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace troupe::view {

int render(LogIndex& log, const std::string& prefix, const RenderOptions& o) {
    Scene scene(prefix);
    log.load(0, scene);
    if (!scene.has_geometry()) {
        std::fprintf(stderr, "troupe-view render: the log has no trial geometry\n");
        return 1;
    }
    FrameLayout layout;
    try {
        layout = frame_layout(*scene.geometry(), o.width_px);  // every frame of a clip is this size
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "troupe-view render: %s\n", e.what());
        return 1;
    }
    const int width = layout.width_px, height = layout.height_px;

    const std::string ext = std::filesystem::path(o.out).extension().string();
    const bool still = ext == ".png";
    if (!still && ext != ".mp4" && ext != ".gif") {
        std::fprintf(stderr, "troupe-view render: --out must end in .png, .mp4 or .gif (got '%s')\n", o.out.c_str());
        return troupe::kExitUsage;
    }
    FramePainter painter(still ? 1 : std::max(1, o.trail_frames));
    const auto draw = [&](std::size_t snapshot) {
        log.load(snapshot, scene);
        try {
            painter.draw(scene, layout);
            return true;
        } catch (const std::exception& e) {
            std::fprintf(stderr, "troupe-view render: %s\n", e.what());
            return false;
        }
    };
    int status = 0;
    if (still) {
        const std::size_t i = log.at_time(o.from_s);
        if (!draw(i)) {
            status = 1;
        } else if (!painter.write_png(o.out)) {
            std::fprintf(stderr, "troupe-view render: cannot write %s\n", o.out.c_str());
            status = 1;
        } else {
            std::printf("troupe-view render: %s: step %lld, %d x %d px\n", o.out.c_str(),
                        static_cast<long long>(log.snapshots()[i].step), width, height);
        }
    } else {
        const double end = o.to_s < 0 ? log.snapshots().back().sim_time_s : std::min(o.to_s, log.snapshots().back().sim_time_s);
        const std::string filter = ext == ".gif" ? " -vf \"split[a][b];[a]palettegen[p];[b][p]paletteuse\"" : " -pix_fmt yuv420p";
        const std::string cmd = "ffmpeg -loglevel error -y -f rawvideo -pix_fmt bgra -s " + std::to_string(width) + "x" +
                                std::to_string(height) + " -r " + std::to_string(o.fps) + " -i -" + filter + " '" + o.out + "'";
        FILE* pipe = ::popen(cmd.c_str(), "w");
        if (pipe == nullptr) {
            std::fprintf(stderr, "troupe-view render: cannot start ffmpeg\n");
            status = 1;
        } else {
            const double dt = o.speed / o.fps;
            long frames = 0;
            for (double now = o.from_s; now <= end + 1e-9 && status == 0; now += dt, ++frames)
                if (!draw(log.at_time(now)) || !painter.write_bgra(pipe)) status = 1;
            if (::pclose(pipe) != 0) status = 1;
            if (status != 0) std::fprintf(stderr, "troupe-view render: ffmpeg failed writing %s\n", o.out.c_str());
            else std::printf("troupe-view render: %s: %ld frames, %d x %d px, %.1f fps\n", o.out.c_str(), frames, width, height, o.fps);
        }
    }
    return status;
}

}  // namespace troupe::view
