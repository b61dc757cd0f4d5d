// Floor plans: the rectangle merge covers exactly the wall pixels with few
// shapes, the outline runs along the pixel boundaries, the laser sees a
// plan's walls where they are, PNG / PGM / PBM of one plan load alike, every
// bad input is an error naming file, line and key, and the wall index gives
// the same readings as a scan of every wall.
#include "floor_plan.hpp"
#include "floor_plan_image.hpp"
#include "floor_plan_section.hpp"
#include "lcm_codec.hpp"
#include "simulation.hpp"
#include "test_worlds.hpp"
#include "world_errors.hpp"
#include "world_loader.hpp"

#include "devices/blobfinder.hpp"
#include "devices/bumper.hpp"
#include "devices/fiducial.hpp"
#include "devices/laser.hpp"
#include "devices/ranger.hpp"
#include "rng.hpp"
#include "sensor_scene.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <troupe_lcm/world_geometry_t.hpp>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

using namespace troupe;
namespace fs = std::filesystem;

namespace {

// A plan from rows of text: '#' is wall, anything else free; row 0 is the top.
FloorPlanDef plan_of(const std::vector<std::string>& rows, double px_m = 1.0, double ox = 0.0, double oy = 0.0) {
    FloorPlanDef p;
    p.height_px = static_cast<int>(rows.size());
    p.width_px = static_cast<int>(rows[0].size());
    for (const auto& r : rows)
        for (char c : r) p.occupied.push_back(c == '#' ? 1 : 0);
    p.size_x_m = px_m * p.width_px;
    p.size_y_m = px_m * p.height_px;
    p.origin_x_m = ox;
    p.origin_y_m = oy;
    return p;
}

// Each occupied pixel in exactly one rectangle, no free pixel in any.
void expect_exact_cover(const FloorPlanDef& p, const std::vector<PixelRect>& rects) {
    std::vector<int> hits(p.occupied.size(), 0);
    for (const PixelRect& r : rects) {
        ASSERT_LT(r.col_begin, r.col_end);
        ASSERT_LT(r.row_begin, r.row_end);
        for (int row = r.row_begin; row < r.row_end; ++row)
            for (int col = r.col_begin; col < r.col_end; ++col) ++hits[static_cast<std::size_t>(row * p.width_px + col)];
    }
    for (std::size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i], p.occupied[i] ? 1 : 0) << "pixel " << i;
}

// A building-like plan: an outer wall 3 px thick and a cross of inner walls with doorways.
FloorPlanDef rooms_plan(int w, int h) {
    FloorPlanDef p;
    p.width_px = w;
    p.height_px = h;
    p.occupied.assign(static_cast<std::size_t>(w * h), 0);
    auto set = [&](int c0, int r0, int c1, int r1) {
        for (int r = r0; r < r1; ++r)
            for (int c = c0; c < c1; ++c) p.occupied[static_cast<std::size_t>(r * w + c)] = 1;
    };
    set(0, 0, w, 3);
    set(0, h - 3, w, h);
    set(0, 0, 3, h);
    set(w - 3, 0, w, h);
    set(w / 2 - 1, 0, w / 2 + 2, h / 2 - 10);       // a vertical wall with a doorway
    set(w / 2 - 1, h / 2 + 10, w / 2 + 2, h);
    set(0, h / 2 - 1, w / 4, h / 2 + 2);            // a horizontal wall with a doorway
    set(w / 4 + 20, h / 2 - 1, w, h / 2 + 2);
    p.size_x_m = w * 0.05;
    p.size_y_m = h * 0.05;
    return p;
}

std::string temp_dir() {
    static const std::string dir = [] {
        std::string d = (fs::temp_directory_path() / ("troupe-floor-plan-" + std::to_string(::getpid()))).string();
        fs::create_directories(d);
        return d;
    }();
    return dir;
}

std::string write_file(const std::string& name, const std::string& bytes) {
    const std::string path = temp_dir() + "/" + name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

// The plan as an 8-bit grey PNG (walls black), written with libpng.
std::string write_png(const std::string& name, const FloorPlanDef& p, int format = PNG_FORMAT_GRAY) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = static_cast<png_uint_32>(p.width_px);
    image.height = static_cast<png_uint_32>(p.height_px);
    image.format = static_cast<png_uint_32>(format);
    const std::size_t channels = PNG_IMAGE_PIXEL_CHANNELS(image.format);
    std::vector<std::uint8_t> px(p.occupied.size() * channels);
    for (std::size_t i = 0; i < p.occupied.size(); ++i)
        for (std::size_t k = 0; k < channels; ++k) {
            const bool alpha = (channels == 2 && k == 1) || (channels == 4 && k == 3);
            px[i * channels + k] = alpha ? 255 : (p.occupied[i] ? 0 : 255);
        }
    const std::string path = temp_dir() + "/" + name;
    EXPECT_TRUE(png_image_write_to_file(&image, path.c_str(), 0, px.data(), 0, nullptr)) << image.message;
    return path;
}

std::string pgm_binary(const FloorPlanDef& p) {
    std::string s = "P5\n" + std::to_string(p.width_px) + " " + std::to_string(p.height_px) + "\n255\n";
    for (auto o : p.occupied) s.push_back(o ? '\x10' : '\xf0');
    return s;
}

std::string pgm_ascii(const FloorPlanDef& p) {
    std::string s = "P2\n# a comment\n" + std::to_string(p.width_px) + " " + std::to_string(p.height_px) + "\n15\n";
    for (auto o : p.occupied) s += o ? "2 " : "13 ";
    return s;
}

std::string pbm_binary(const FloorPlanDef& p) {
    std::string s = "P4\n" + std::to_string(p.width_px) + " " + std::to_string(p.height_px) + "\n";
    for (int r = 0; r < p.height_px; ++r)
        for (int c0 = 0; c0 < p.width_px; c0 += 8) {
            unsigned char byte = 0;
            for (int b = 0; b < 8 && c0 + b < p.width_px; ++b)
                if (p.occupied_at(c0 + b, r)) byte |= static_cast<unsigned char>(0x80 >> b);  // 1 = black
            s.push_back(static_cast<char>(byte));
        }
    return s;
}

std::string pbm_ascii(const FloorPlanDef& p) {
    std::string s = "P1\n" + std::to_string(p.width_px) + " " + std::to_string(p.height_px) + "\n";
    for (int r = 0; r < p.height_px; ++r) {
        for (int c = 0; c < p.width_px; ++c) s += p.occupied_at(c, r) ? "1" : "0";
        s += "\n";
    }
    return s;
}

std::string ppm_binary(const FloorPlanDef& p) {
    std::string s = "P6\n" + std::to_string(p.width_px) + " " + std::to_string(p.height_px) + "\n255\n";
    for (auto o : p.occupied) s += o ? std::string("\x40\x00\x00", 3) : std::string("\xff\xff\x00", 3);  // dark red, yellow
    return s;
}

// A world file naming the image, in the temp folder, with a robot at (x, y).
std::string world_text(const std::string& plan_keys, const std::string& extra = "") {
    return "floor_plan: {" + plan_keys + "}\n" + extra + "home: {x_min_m: 1, x_max_m: 2, y_min_m: 1, y_max_m: 2}\n";
}

double distance_to(const Segment& s, const Vec2& p) {
    const Vec2 e = s.b - s.a;
    const double t = e.squaredNorm() > 0 ? std::clamp((p - s.a).dot(e) / e.squaredNorm(), 0.0, 1.0) : 0.0;
    return (s.a + t * e - p).norm();
}

std::string error_of(const std::string& text) { return test::world_error_of(text, temp_dir() + "/plan_world.yaml"); }

}  // namespace

TEST(FloorPlanMerge, CoversExactlyTheWallPixelsOfRandomGrids) {
    std::mt19937 gen(5);
    for (int trial = 0; trial < 200; ++trial) {
        FloorPlanDef p;
        p.width_px = 1 + static_cast<int>(gen() % 30);
        p.height_px = 1 + static_cast<int>(gen() % 30);
        const auto density = gen() % 100;
        for (int i = 0; i < p.width_px * p.height_px; ++i) p.occupied.push_back(gen() % 100 < density ? 1 : 0);
        p.size_x_m = p.width_px;
        p.size_y_m = p.height_px;
        expect_exact_cover(p, merge_occupied(p));
    }
}

TEST(FloorPlanMerge, ABuildingOfBigRoomsTakesFewRectangles) {
    const FloorPlanDef p = rooms_plan(1000, 800);
    const auto rects = merge_occupied(p);
    expect_exact_cover(p, rects);
    EXPECT_LE(rects.size(), 16u) << "800k pixels, 8 walls";
    // A room outline: a top and bottom run, two side walls between them.
    const FloorPlanDef box = plan_of({"#####", "#...#", "#...#", "#####"});
    EXPECT_EQ(merge_occupied(box).size(), 4u);
}

TEST(FloorPlanMerge, RectanglesInTheWorldFrameHaveRowZeroAtTheTop) {
    // A 4 x 2 px plan at 0.5 m a pixel from (1, 2): the wall pixel at column 1, row 0 spans x 1.5..2, y 2.5..3.
    const FloorPlanDef p = plan_of({".#..", "...."}, 0.5, 1.0, 2.0);
    const auto rects = merge_occupied(p);
    ASSERT_EQ(rects.size(), 1u);
    const RectDef r = world_rect(p, rects[0]);
    EXPECT_DOUBLE_EQ(r.x_min_m, 1.5);
    EXPECT_DOUBLE_EQ(r.x_max_m, 2.0);
    EXPECT_DOUBLE_EQ(r.y_min_m, 2.5);
    EXPECT_DOUBLE_EQ(r.y_max_m, 3.0);
}

TEST(FloorPlanOutline, ABlockHasFourEdgesAndRunsMerge) {
    const FloorPlanDef p = plan_of({"....", ".##.", ".##.", "...."});
    const auto segs = outline_segments(p);
    ASSERT_EQ(segs.size(), 4u);
    // Horizontal first, top to bottom: y = 3 and y = 1, from x 1 to 3; then vertical at x = 1 and 3.
    EXPECT_EQ(segs[0].a, Vec2(1, 3));
    EXPECT_EQ(segs[0].b, Vec2(3, 3));
    EXPECT_EQ(segs[1].a, Vec2(1, 1));
    EXPECT_EQ(segs[1].b, Vec2(3, 1));
    EXPECT_EQ(segs[2].a, Vec2(1, 3));
    EXPECT_EQ(segs[2].b, Vec2(1, 1));
    EXPECT_EQ(segs[3].a, Vec2(3, 3));
    EXPECT_EQ(segs[3].b, Vec2(3, 1));
}

TEST(FloorPlanOutline, AnL_ShapeHasSixEdgesAndTheImageEdgeCounts) {
    const FloorPlanDef l = plan_of({"#..", "#..", "###"});
    EXPECT_EQ(outline_segments(l).size(), 6u);
    double length = 0;
    for (const Segment& s : outline_segments(l)) length += (s.b - s.a).norm();
    EXPECT_DOUBLE_EQ(length, 12.0);  // the L's perimeter: 3 + 3 + 1 + 2 + 2 + 1
    EXPECT_TRUE(outline_segments(plan_of({"...", "..."})).empty());
}

TEST(FloorPlanSensing, TheLaserSeesAPlanWallAtItsDistance) {
    // 10 x 10 m arena; a plan of 100 x 100 px at 0.1 m: a wall from x = 6.0 to 6.5 m, full height.
    WorldDef w = test::bare_world(10.0);
    FloorPlanDef p;
    p.width_px = p.height_px = 100;
    p.size_x_m = p.size_y_m = 10.0;
    p.occupied.assign(100 * 100, 0);
    for (int r = 0; r < 100; ++r)
        for (int c = 60; c < 65; ++c) p.occupied[static_cast<std::size_t>(r * 100 + c)] = 1;
    w.floor_plan = p;
    test::add_robot(w, "r0", 2.0, 5.0, 0.0);
    test::add_robot(w, "r1", 9.0, 5.0, kPi);
    Simulation sim(w, 1);
    EXPECT_NEAR(sim.readings(0).laser.ranges_m[90], 4.0, 1e-4);   // ahead: the wall's face at x = 6
    EXPECT_NEAR(sim.readings(1).laser.ranges_m[90], 2.5, 1e-4);   // from the other side: its face at x = 6.5
    EXPECT_NEAR(sim.readings(0).laser.ranges_m[90 + 45], 4.0 * std::sqrt(2.0), 1e-4);
    // And the body stops at it: driving ahead for 20 s leaves the robot's front short of x = 6.
    for (int k = 0; k < 200; ++k) {
        sim.set_command(0, {0.5, 0.0, GripperAction::None});
        sim.step();
    }
    EXPECT_LT(sim.robot_pose(0).x_m, 6.0 - 0.15 + 0.02);
    EXPECT_GT(sim.robot_pose(0).x_m, 5.5);
}

TEST(FloorPlanImages, PngPgmPbmAndPpmOfOnePlanLoadTheSame) {
    const FloorPlanDef p = plan_of({"##########", "#........#", "#..###...#", "#........#", "##########", "#.#.#.#.#."}, 0.1);
    std::vector<std::string> paths = {
        write_png("plan.png", p),
        write_png("plan_rgba.png", p, PNG_FORMAT_RGBA),
        write_file("plan.pgm", pgm_binary(p)),
        write_file("plan_ascii.pgm", pgm_ascii(p)),
        write_file("plan.pbm", pbm_binary(p)),
        write_file("plan_ascii.pbm", pbm_ascii(p)),
        write_file("plan.ppm", ppm_binary(p)),
    };
    for (const std::string& path : paths) {
        const OccupancyImage img = read_occupancy_image(path, 0.5);
        EXPECT_EQ(img.width_px, p.width_px) << path;
        EXPECT_EQ(img.height_px, p.height_px) << path;
        EXPECT_EQ(img.occupied, p.occupied) << path;
    }
    // Through the world file too: relative to its folder; the arena defaults to the plan's extent.
    const WorldDef w = load_world_text(world_text("image: plan.pbm, size_m: [10, 6], origin_m: [0.5, 1]"),
                                       temp_dir() + "/plan_world.yaml");
    ASSERT_TRUE(w.floor_plan.has_value());
    EXPECT_EQ(w.floor_plan->occupied, p.occupied);
    EXPECT_DOUBLE_EQ(w.arena.width_m, 10.5);
    EXPECT_DOUBLE_EQ(w.arena.height_m, 7.0);
}

TEST(FloorPlanImages, ThresholdAndTransparency) {
    // Greys 0.2, 0.4, 0.6, 0.8 of 255: threshold 0.5 walls the first two; 0.3 only the first.
    const std::string grey = std::string("P5 4 1 255\n") + static_cast<char>(51) + static_cast<char>(102) +
                             static_cast<char>(153) + static_cast<char>(204);
    const std::string path = write_file("greys.pgm", grey);
    EXPECT_EQ(read_occupancy_image(path, 0.5).occupied, (std::vector<std::uint8_t>{1, 1, 0, 0}));
    EXPECT_EQ(read_occupancy_image(path, 0.3).occupied, (std::vector<std::uint8_t>{1, 0, 0, 0}));
    EXPECT_EQ(read_occupancy_image(path, 0.0).occupied, (std::vector<std::uint8_t>{0, 0, 0, 0}));
    // A black pixel with alpha 0 is free.
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = 2;
    image.height = 1;
    image.format = PNG_FORMAT_GA;
    const std::uint8_t px[] = {0, 255, 0, 0};
    const std::string png = temp_dir() + "/alpha.png";
    ASSERT_TRUE(png_image_write_to_file(&image, png.c_str(), 0, px, 0, nullptr));
    EXPECT_EQ(read_occupancy_image(png, 0.5).occupied, (std::vector<std::uint8_t>{1, 0}));
}

TEST(FloorPlanErrors, EachBadInputIsNamedWithFileLineAndKey) {
    const FloorPlanDef p = plan_of({"#...", "...."}, 0.5);
    write_file("ok.pgm", pgm_binary(p));
    write_file("text.png", "this is not an image\n");
    write_file("empty.pgm", "");
    write_file("zero.pgm", "P5 0 0 255\n");
    write_file("huge.pgm", "P5 20000 20000 255\n");
    write_file("wide.pgm", "P5 16385 1 255\n");
    write_file("truncated.pgm", "P5 10 10 255\nabc");
    write_file("junk_ascii.pbm", "P1 3 2\n0 1 x\n");
    fs::create_directories(temp_dir() + "/a_folder.png");
    {  // A checkerboard of 400 x 400 px: 80,000 one-pixel walls, more rectangles than a plan may make.
        std::string board = "P5 400 400 255\n";
        for (int r = 0; r < 400; ++r)
            for (int c = 0; c < 400; ++c) board.push_back((r + c) % 2 ? '\xff' : '\x00');
        write_file("checkerboard.pgm", board);
    }
    // A PNG whose header claims 20000 x 20000 px and has (almost) no pixel data.
    {
        auto chunk = [](const std::string& kind_and_data) {
            std::string out;
            const auto len = static_cast<std::uint32_t>(kind_and_data.size() - 4);
            for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<char>((len >> s) & 0xff));
            out += kind_and_data;
            const unsigned long crc = crc32(0, reinterpret_cast<const Bytef*>(kind_and_data.data()), static_cast<uInt>(kind_and_data.size()));
            for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<char>((crc >> s) & 0xff));
            return out;
        };
        const std::string png = "\x89PNG\r\n\x1a\n" + chunk(std::string("IHDR\x00\x00\x4e\x20\x00\x00\x4e\x20\x08\x00\x00\x00\x00", 17)) +
                                chunk("IDAT") + chunk("IEND");
        write_file("huge.png", png);
    }
    struct Case { std::string keys, extra, where, what; };
    const std::vector<Case> cases = {
        {"image: missing.png, size_m: [2, 1]", "", "plan_world.yaml:1:", "floor_plan.image: the floor-plan image"},
        {"image: missing.png, size_m: [2, 1]", "", "missing.png", "cannot open"},
        {"image: a_folder.png, size_m: [2, 1]", "", "floor_plan.image", "not a regular file"},
        {"image: text.png, size_m: [2, 1]", "", "floor_plan.image", "is not an image troupe reads"},
        {"image: empty.pgm, size_m: [2, 1]", "", "floor_plan.image", "empty file"},
        {"image: zero.pgm, size_m: [2, 1]", "", "floor_plan.image", "zero.pgm"},
        {"image: huge.pgm, size_m: [2, 1]", "", "floor_plan.image", "at most 16384 px a side and 64 Mpx"},
        {"image: wide.pgm, size_m: [2, 1]", "", "floor_plan.image", "16385 x 1 px"},
        {"image: huge.png, size_m: [2, 1]", "", "floor_plan.image", "20000 x 20000 px"},
        {"image: truncated.pgm, size_m: [2, 1]", "", "floor_plan.image", "not a readable PBM/PGM/PPM image"},
        {"image: junk_ascii.pbm, size_m: [2, 1]", "", "floor_plan.image", "not a readable PBM/PGM/PPM image"},
        {"image: '', size_m: [2, 1]", "", "floor_plan.image", "is empty"},
        {"size_m: [2, 1]", "", "floor_plan.image", "missing"},
        {"image: ok.pgm", "", "floor_plan.size_m", "missing"},
        {"image: ok.pgm, size_m: [0, 1]", "", "floor_plan.size_m", "must be > 0"},
        {"image: ok.pgm, size_m: [2, -1]", "", "floor_plan.size_m", "must be > 0"},
        {"image: ok.pgm, size_m: [2, 1e9]", "", "floor_plan.size_m", "at most 1000 m"},
        {"image: ok.pgm, size_m: [0.01, 1]", "", "floor_plan.size_m", "a pixel must be at least 0.005 m"},
        {"image: ok.pgm, size_m: [2]", "", "floor_plan.size_m", "must be a pair"},
        {"image: checkerboard.pgm, size_m: [40, 40]", "", "floor_plan.image", "more wall rectangles than a floor plan may make, 65536"},
        {"image: ok.pgm, size_m: [2, 1], threshold: 1.5", "", "floor_plan.threshold", "from 0 (black) to 1 (white)"},
        {"image: ok.pgm, size_m: [2, 1], threshold: -0.1", "", "floor_plan.threshold", "from 0 (black) to 1 (white)"},
        {"image: ok.pgm, size_m: [2, 1], colour: red", "", "floor_plan.colour", "unknown key"},
        {"image: ok.pgm, size_m: [20, 10], origin_m: [-1, 0]", "arena: {width_m: 30, height_m: 30}\n", "floor_plan", "must lie inside the 30 x 30 m arena"},
        {"image: ok.pgm, size_m: [20, 10]", "arena: {width_m: 10, height_m: 30}\n", "floor_plan", "must lie inside"},
        {"image: ok.pgm, size_m: [2, 1], origin_m: [-5, -5]", "", "arena", "missing, and the floor plan"},
        {"image: ok.pgm, size_m: [4, 4]", "robots: [{name: r0, x_m: 0.5, y_m: 3.5}]\n", "robots[0] (r0)", "overlaps a wall of the floor plan"},
    };
    for (const Case& c : cases) {
        const std::string msg = error_of(world_text(c.keys, c.extra));
        EXPECT_NE(msg.find(c.where), std::string::npos) << c.keys << "\nmessage: " << msg;
        EXPECT_NE(msg.find(c.what), std::string::npos) << c.keys << "\nmessage: " << msg;
    }
    // And a good one loads, its robot clear of the wall pixel.
    EXPECT_EQ(error_of(world_text("image: ok.pgm, size_m: [4, 2]", "robots: [{name: r0, x_m: 3, y_m: 1}]\n")), "");
}

TEST(FloorPlanErrors, AFifoIsRefusedWithoutWaiting) {
    const std::string fifo = temp_dir() + "/plan.fifo";
    fs::remove(fifo);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string msg = error_of(world_text("image: plan.fifo, size_m: [2, 1]"));
    EXPECT_NE(msg.find("floor_plan.image"), std::string::npos) << msg;
    EXPECT_NE(msg.find("FIFO"), std::string::npos) << msg;
}

TEST(FloorPlanWire, GeometryCarriesThePlansRectangles) {
    WorldDef w = test::bare_world(10.0);
    w.floor_plan = plan_of({"##..", "....", "...#"}, 1.0, 2.0, 3.0);
    troupe_lcm::world_geometry_t g;
    encode_geometry(w, g);
    ASSERT_EQ(g.floor_plan_rects_count, 2);
    EXPECT_EQ(g.floor_plan_x_min_m, (std::vector<float>{2.0f, 5.0f}));
    EXPECT_EQ(g.floor_plan_x_max_m, (std::vector<float>{4.0f, 6.0f}));
    EXPECT_EQ(g.floor_plan_y_min_m, (std::vector<float>{5.0f, 3.0f}));
    EXPECT_EQ(g.floor_plan_y_max_m, (std::vector<float>{6.0f, 4.0f}));
    encode_geometry(test::bare_world(10.0), g);
    EXPECT_EQ(g.floor_plan_rects_count, 0);
    EXPECT_TRUE(g.floor_plan_x_min_m.empty());
}

// The index against the full scan: random walls (long, short, diagonal, some outside the arena),
// robots and pucks; every device reads bit for bit the same either way.
TEST(WallIndex, DevicesReadTheSameAsAScanOfEveryWall) {
    std::mt19937 gen(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int world = 0; world < 40; ++world) {
        const double side = 4.0 + 40.0 * u(gen);
        SensorScene indexed(side, side, 1.0, 0.5);
        const int walls = static_cast<int>(gen() % 400);
        for (int i = 0; i < walls; ++i) {
            const Vec2 a{side * u(gen), side * u(gen)};
            const double len = (i % 7 == 0) ? side * u(gen) : 2.0 * u(gen);
            const double ang = (i % 3 == 0) ? kPi / 2 * static_cast<double>(gen() % 4) : 2 * kPi * u(gen);
            Vec2 b = a + len * Vec2{std::cos(ang), std::sin(ang)};
            if (i % 50 == 0) b += Vec2{side, 0.5 * side};  // reaching outside the arena
            indexed.interior_walls.push_back({a, b});
        }
        for (int i = 0; i < 12; ++i) {
            indexed.robot_positions.push_back({side * u(gen), side * u(gen)});
            indexed.robot_yaws_rad.push_back(2 * kPi * u(gen));
            indexed.robot_radii_m.push_back(0.15);
            indexed.robot_present.push_back(1);
            indexed.robot_fiducial_ids.push_back(i + 1);
        }
        indexed.max_robot_radius_m = 0.15;
        for (int i = 0; i < 60; ++i) {
            indexed.puck_positions.push_back({side * u(gen), side * u(gen)});
            indexed.puck_colours.push_back(Colour::Green);
            indexed.puck_visible.push_back(1);
        }
        indexed.puck_radius_m = 0.05;
        indexed.robot_grid.rebuild(indexed.robot_positions, indexed.robot_present);
        indexed.puck_grid.rebuild(indexed.puck_positions, indexed.puck_visible);
        indexed.beacons = {{1000, side / 2, side / 2}};
        SensorScene scanned = indexed;  // its index is empty: it visits every wall
        indexed.index_walls();
        ASSERT_EQ(indexed.wall_index.size(), indexed.interior_walls.size());

        LaserDef laser;
        laser.max_range_m = 1.0 + 10.0 * u(gen);
        CameraDef camera;
        camera.max_range_m = 3.0;
        camera.fov_deg = 90.0;
        RangerDef ranger;
        ranger.beams = ring_beams(8, 0.15, 0.0);
        FiducialDef fiducial;
        BumperDef bumper;
        bumper.segments = even_segments(6);
        bumper.contact_tolerance_m = 0.3;  // wide, so that walls press it often
        for (int r = 0; r < 12; ++r) {
            const auto k = static_cast<std::size_t>(r);
            const Pose2 pose{indexed.robot_positions[k].x(), indexed.robot_positions[k].y(), indexed.robot_yaws_rad[k]};
            const SenseContext a{indexed, r, pose, 0.15, nullptr}, b{scanned, r, pose, 0.15, nullptr};
            LaserScan la, lb;
            sense(laser, a, la);
            sense(laser, b, lb);
            EXPECT_EQ(la.ranges_m, lb.ranges_m);
            BlobfinderData ba, bb;
            sense(camera, a, ba);
            sense(camera, b, bb);
            ASSERT_EQ(ba.blobs.size(), bb.blobs.size());
            for (std::size_t i = 0; i < ba.blobs.size(); ++i) EXPECT_EQ(ba.blobs[i].range_m, bb.blobs[i].range_m);
            RangerData ra, rb;
            sense(ranger, a, ra);
            sense(ranger, b, rb);
            EXPECT_EQ(ra.ranges_m, rb.ranges_m);
            FiducialData fa, fb;
            sense(fiducial, a, fa);
            sense(fiducial, b, fb);
            ASSERT_EQ(fa.items.size(), fb.items.size());
            for (std::size_t i = 0; i < fa.items.size(); ++i) EXPECT_EQ(fa.items[i].id, fb.items[i].id);
            BumperData ua, ub;
            sense(bumper, a, ua);
            sense(bumper, b, ub);
            EXPECT_EQ(ua.pressed, ub.pressed);
        }
    }
}

TEST(WallIndex, ReportsEachWallOnceAndEveryWallWithinReach) {
    std::mt19937 gen(3);
    std::uniform_real_distribution<double> u(0.0, 30.0);
    std::vector<Segment> walls;
    for (int i = 0; i < 500; ++i) walls.push_back({{u(gen), u(gen)}, {u(gen), u(gen)}});
    WallIndex index;
    index.build(walls, 30.0, 30.0);
    for (int q = 0; q < 200; ++q) {
        const Vec2 c{u(gen), u(gen)};
        const double reach = u(gen) / 3;
        std::vector<int> seen(walls.size(), 0);
        index.for_each_near(c, reach, [&](int s) { ++seen[static_cast<std::size_t>(s)]; });
        for (std::size_t s = 0; s < walls.size(); ++s) {
            ASSERT_LE(seen[s], 1);
            if (distance_to(walls[s], c) <= reach) {
                EXPECT_EQ(seen[s], 1) << "wall " << s;
            }
        }
    }
}

TEST(FloorPlanSensing, APlaceOnAPlanWallIsNotFreeForAWorldEvent) {
    WorldDef w = test::bare_world(10.0);
    w.floor_plan = plan_of({"..........", "..........", ".....#####", "..........", ".........."}, 1.0, 0.0, 5.0);
    Simulation sim(w, 1);
    EXPECT_FALSE(sim.is_free({7.5, 7.5}, 0.1)) << "on the wall: row 2 spans y 7..8";
    EXPECT_FALSE(sim.is_free({7.5, 6.95}, 0.1)) << "touching it from below";
    EXPECT_TRUE(sim.is_free({7.5, 6.5}, 0.1));
    EXPECT_TRUE(sim.is_free({2.5, 7.5}, 0.1));
}
