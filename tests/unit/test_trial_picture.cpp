// A live in-process trial drawn to RGB bytes (tools/inprocess/trial_picture.hpp),
// checked as a user of the picture would: an env1 trial of the standard
// algorithm, some steps in, has each robot's body at the pixel its GPS
// position maps to by docs/VIEWER.md's transform, each puck on the floor in
// its colour at its pixel, no puck drawn where a home one lies, and the
// image the size the same page gives; the same frame asked for twice is the
// same bytes, a later one is not; it is, byte for byte, the still troupe-view
// render draws of the same trial's recording; and a bad width is refused by name.
#include "colour.hpp"
#include "inprocess_trial.hpp"
#include "log_index.hpp"
#include "palette.hpp"
#include "render.hpp"
#include "trial_picture.hpp"
#include "trial_recorder.hpp"
#include "world_loader.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

using namespace troupe;
namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t kSeed = 4;
constexpr int kSteps = 1500;  // 150 s: robots spread over the arena, some pucks home, most on the floor
constexpr int kWidthPx = 800;

WorldDef env1() { return load_world_file(std::string(TROUPE_SOURCE_DIR) + "/worlds/env1.yaml"); }

// docs/VIEWER.md, "Stills and clips": a 24 px header, a 16 px margin, s = (W - 32) / arena width.
struct Documented {
    double scale, arena_h;
    double px(double x) const { return 16 + scale * x; }
    double py(double y) const { return 24 + 16 + scale * (arena_h - y); }
};
Documented documented(const WorldDef& w, int width_px) { return {(width_px - 32.0) / w.arena.width_m, w.arena.height_m}; }

// The pixel that holds the image point (x, y), as 0xRRGGBB.
std::int32_t pixel(const view::RgbFrame& f, double x, double y) {
    const int col = static_cast<int>(std::floor(x)), row = static_cast<int>(std::floor(y));
    if (col < 0 || row < 0 || col >= f.width_px || row >= f.height_px) return -1;
    const std::size_t at = (static_cast<std::size_t>(row) * static_cast<std::size_t>(f.width_px) + static_cast<std::size_t>(col)) * 3;
    return (f.rgb[at] << 16) | (f.rgb[at + 1] << 8) | f.rgb[at + 2];
}

void run(InProcessTrial& t, int steps) {
    for (int k = 0; k < steps && !t.trial().finished(); ++k) t.step();
}

}  // namespace

TEST(TrialPicture, AnEnv1TrialIsDrawnWithEveryRobotAndPuckAtThePixelItsPositionMapsTo) {
    const WorldDef w = env1();
    InProcessTrial t(w, "standard", kSeed);
    TrialPicture picture(t.trial());
    run(t, kSteps);
    ASSERT_FALSE(t.trial().finished());
    const view::RgbFrame f = picture.rgb(kWidthPx);

    // The size: W as asked (even), and a height of ceil(56 + s * arena height) made even, plus 2.
    const Documented d = documented(w, kWidthPx);
    EXPECT_EQ(f.width_px, kWidthPx);
    EXPECT_EQ(f.height_px, static_cast<int>(std::ceil(56 + d.scale * w.arena.height_m)) / 2 * 2 + 2);
    EXPECT_EQ(f.rgb.size(), static_cast<std::size_t>(f.width_px) * static_cast<std::size_t>(f.height_px) * 3);

    const Simulation& sim = t.sim();
    // Each robot: its body's grey half a radius from the pixel its GPS position maps to, away from the
    // heading line, inside the behaviour ring (a neighbour's name label may cover some of those points, never all).
    for (int i = 0; i < sim.robot_count(); ++i) {
        const Pose2 gps = sim.readings(i).gps;
        const double r = sim.robot_model(i).body.radius_m;
        int body = 0;
        std::string seen;
        for (const double turn_deg : {180.0, 135.0, 225.0, 90.0, 270.0}) {
            const double a = gps.yaw_rad + turn_deg * M_PI / 180.0;
            const std::int32_t rgb = pixel(f, d.px(gps.x_m + 0.5 * r * std::cos(a)), d.py(gps.y_m + 0.5 * r * std::sin(a)));
            body += rgb == view::kRobotRgb;
            seen += " " + std::to_string(rgb);
        }
        EXPECT_GT(body, 0) << "robot " << i << " at (" << gps.x_m << ", " << gps.y_m << "): pixels" << seen;
        // And not the same grey a body and a half away, behind it (the body is where the GPS says, not elsewhere).
        EXPECT_NE(pixel(f, d.px(gps.x_m - 2.5 * r * std::cos(gps.yaw_rad)), d.py(gps.y_m - 2.5 * r * std::sin(gps.yaw_rad))), view::kRobotRgb)
            << "robot " << i;
    }

    // Pucks: one on the floor is a disc of its colour at its pixel (where no robot, ring or name
    // label may cover it); a home one is not drawn at all.
    int floor = 0, home = 0;
    for (int p = 0; p < static_cast<int>(w.pucks.size()); ++p) {
        const Pose2 at = sim.puck_pose(p);
        const std::int32_t rgb = pixel(f, d.px(at.x_m), d.py(at.y_m));
        const std::int32_t colour = rgb_of(sim.puck_colour(p));
        if (sim.puck_status(p) == PuckStatus::Home) {
            EXPECT_NE(rgb, colour) << "puck " << p << " is home, and drawn at (" << at.x_m << ", " << at.y_m << ")";
            ++home;
            continue;
        }
        if (sim.puck_status(p) != PuckStatus::InArena) continue;  // carried: under its robot
        bool covered = false;
        for (int i = 0; i < sim.robot_count(); ++i) {
            const Pose2 r = sim.robot_pose(i);
            covered = covered || std::hypot(at.x_m - r.x_m, at.y_m - r.y_m) < 1.0;
        }
        if (covered) continue;
        EXPECT_EQ(rgb, colour) << "puck " << p << " at (" << at.x_m << ", " << at.y_m << ")";
        ++floor;
    }
    EXPECT_GE(floor, 8) << "pucks on the floor clear of every robot, checked";
    EXPECT_GE(home, 1) << "pucks home, checked";
}

TEST(TrialPicture, TheSameFrameTwiceIsTheSameBytesAndALaterOneIsNot) {
    InProcessTrial t(env1(), "standard", kSeed);
    TrialPicture picture(t.trial());
    run(t, 99);
    picture.rgb(640);  // the trails begin
    t.step();
    const view::RgbFrame a = picture.rgb(640), b = picture.rgb(640);
    ASSERT_EQ(a.width_px, b.width_px);
    ASSERT_EQ(a.height_px, b.height_px);
    EXPECT_TRUE(a.rgb == b.rgb) << "painting twice in a row, without a step between";
    t.step();
    EXPECT_FALSE(picture.rgb(640).rgb == a.rgb) << "a step later the robots have moved";
    // An odd width is made even, as troupe-view render makes it.
    EXPECT_EQ(picture.rgb(641).width_px, 640);
}

TEST(TrialPicture, ALiveFrameIsTheStillRenderDrawsOfTheSameTrialsRecording) {
    const WorldDef w = env1();
    const fs::path log = fs::temp_directory_path() / ("troupe-picture-" + std::to_string(::getpid()) + ".lcmlog");
    view::RgbFrame live;
    {
        InProcessTrial t(w, "standard", kSeed);
        TrialRecorder recorder(log.string(), "TROUPE", 7, FeedSchedule{});
        t.record(recorder);
        TrialPicture picture(t.trial(), 1);  // a still has no trail
        run(t, 300);
        live = picture.rgb(kWidthPx);
    }
    view::LogIndex index(log.string(), "TROUPE");
    view::RenderOptions o;
    o.out = (fs::temp_directory_path() / ("troupe-picture-" + std::to_string(::getpid()) + ".png")).string();
    o.from_s = 1e9;  // the last snapshot: step 300's
    o.width_px = kWidthPx;
    ASSERT_EQ(view::render(index, "TROUPE", o), 0);

    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    ASSERT_TRUE(png_image_begin_read_from_file(&image, o.out.c_str())) << image.message;
    image.format = PNG_FORMAT_RGB;
    std::vector<std::uint8_t> still(PNG_IMAGE_SIZE(image));
    ASSERT_TRUE(png_image_finish_read(&image, nullptr, still.data(), 0, nullptr)) << image.message;
    EXPECT_EQ(static_cast<int>(image.width), live.width_px);
    EXPECT_EQ(static_cast<int>(image.height), live.height_px);
    EXPECT_TRUE(still == live.rgb) << "the live frame and the recording's still differ";
    fs::remove(log);
    fs::remove(o.out);
}

TEST(TrialPicture, AWidthOutOfRangeIsRefusedByName) {
    InProcessTrial t(env1(), "standard", kSeed);
    TrialPicture picture(t.trial());
    for (const int width : {0, 63, 4097}) {
        try {
            picture.rgb(width);
            ADD_FAILURE() << "width " << width << " was taken";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("frame width " + std::to_string(width) + " px"), std::string::npos) << e.what();
        }
    }
    EXPECT_THROW(TrialPicture(t.trial(), 0), std::invalid_argument);
    EXPECT_EQ(picture.rgb(64).width_px, 64) << "a good width after bad ones";
}
