// One frame of a Scene drawn with Cairo: the picture of troupe-view render
// (the arena and its walls, the homes, obstacles and beacons, every puck not
// home in its colour, the movable objects, every robot with its heading,
// behaviour ring and name, a trail, and a header with the world, the step,
// the simulated time, Util_Final and the pucks home per colour). render.cpp
// writes its frames to PNG or to ffmpeg; a caller in the same process (an
// in-process trial's rgb_array) takes them as RGB bytes.
//
// The layout is fixed and documented (docs/VIEWER.md, "Stills and clips") so
// that a body's pixel can be found from its position: for an image W pixels
// wide, a 24 px header, a 16 px margin, s = (W - 32) / arena width pixels per
// metre, world (x, y) at pixel (16 + s x, 40 + s (arena height - y)), and a
// height of ceil(56 + s arena height) rounded down to even, plus 2.
//
// Trails are the painter's state: each frame drawn adds the robots'
// positions, and a trail reaches back trail_frames frames. Everything else
// comes from the scene, so a frame drawn twice is the same bytes twice.
// Cairo stays inside frame_painter.cpp; this header names none of its types.
#pragma once

#include "scene.hpp"

#include <troupe_lcm/world_geometry_t.hpp>

#include <cstdint>
#include <cstdio>
#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace troupe::view {

inline constexpr int kHeaderPx = 24;          // the header line, above the arena
inline constexpr int kMarginPx = 16;          // around the arena
inline constexpr int kMinFrameWidthPx = 64;   // the widths troupe-view render takes (--width)
inline constexpr int kMaxFrameWidthPx = 4096;

// Where the world goes in an image: the documented transform and the image's size.
struct FrameLayout {
    int width_px = 0;
    int height_px = 0;
    double px_per_m = 1.0;
    double arena_height_m = 0.0;
    double px(double x_m) const { return kMarginPx + px_per_m * x_m; }
    double py(double y_m) const { return kHeaderPx + kMarginPx + px_per_m * (arena_height_m - y_m); }
};

// The layout of an image about width_px wide (rounded down to even: a clip's
// yuv420p needs it). Throws std::invalid_argument for a width outside
// kMinFrameWidthPx..kMaxFrameWidthPx or an arena that is not a positive,
// finite size, naming what is wrong.
FrameLayout frame_layout(const troupe_lcm::world_geometry_t& geometry, int width_px);

// An image as RGB bytes: width_px * height_px pixels of R, G, B, row-major,
// the top row first, tightly packed (rgb.size() == width_px * height_px * 3).
struct RgbFrame {
    int width_px = 0;
    int height_px = 0;
    std::vector<std::uint8_t> rgb;
};

class FramePainter {
public:
    // trail_frames: how far back a robot's trail reaches, in frames drawn (1: no trail, as a still). At least 1.
    explicit FramePainter(int trail_frames);
    ~FramePainter();
    FramePainter(const FramePainter&) = delete;
    FramePainter& operator=(const FramePainter&) = delete;

    // The scene's latest snapshot drawn on its geometry, width_px wide (frame_layout()), as RGB.
    // Throws std::invalid_argument when the scene has no geometry or no snapshot yet, or for frame_layout()'s reasons.
    RgbFrame paint(const Scene& scene, int width_px);

    // The same picture at a layout the caller keeps (a clip's frames are all one size), left in the painter.
    void draw(const Scene& scene, const FrameLayout& layout);
    // The last frame drawn: as RGB; into a PNG file (false when it cannot be written); as rows of
    // B, G, R, A bytes (ffmpeg's bgra) to out (false when a write fails).
    RgbFrame rgb() const;
    bool write_png(const std::string& path) const;
    bool write_bgra(std::FILE* out) const;

    // Trails begin again from the next frame (a new trial, a seek).
    void forget_trails() { trails_.clear(); }

private:
    struct Surface;  // Cairo's image surface and context, made again when the size changes
    void make_surface(int width_px, int height_px);

    int trail_frames_;
    std::vector<std::deque<std::pair<double, double>>> trails_;  // per robot, world positions (m), oldest first
    std::unique_ptr<Surface> surface_;
};

}  // namespace troupe::view
