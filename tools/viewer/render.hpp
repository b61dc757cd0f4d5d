// troupe-view render: a recorded trial drawn headless (Cairo), to a still
// (PNG) or a clip (MP4 or GIF, through ffmpeg). The picture is the page's:
// the arena and its walls, the home region, every puck not home in its colour
// (a carried one at its robot's gripper), every robot with its heading, name
// and behaviour, a short trail, and a header with the step, the simulated
// time, Util_Final and the pucks home.
//
// The frames are frame_painter.hpp's, the picture an in-process trial is drawn
// with too; its world-to-image transform is fixed and documented (docs/VIEWER.md),
// so that a test can find a body's pixel from its position: an image of width W
// has a 24 px header, a 16 px margin, and s = (W - 32) / arena width pixels
// per metre; world (x, y) is pixel (16 + s x, 24 + 16 + s (H_arena - y)).
#pragma once

#include "log_index.hpp"

#include <string>

namespace troupe::view {

struct RenderOptions {
    std::string out;           // .png, .mp4 or .gif
    double from_s = 0.0;       // simulated time of the first frame (a still: the frame shown)
    double to_s = -1.0;        // of the last one; < 0: the end of the log
    double fps = 25.0;         // frames per second of the clip
    double speed = 10.0;       // simulated seconds per second of the clip
    int width_px = 800;        // image width; the height follows the arena
    int trail_frames = 50;     // how far back a robot's trail reaches, in frames of the clip
};

// Returns 0, or prints what went wrong and returns non-zero.
int render(LogIndex& log, const std::string& channel_prefix, const RenderOptions& options);

}  // namespace troupe::view
