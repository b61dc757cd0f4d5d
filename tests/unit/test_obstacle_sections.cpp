// The loader's obstacles, object_kinds, objects and homes sections: a good
// file loads as written, and each bad input is an error naming file, line and
// key; counts are bounded so that a few lines of YAML aliases cannot ask for
// gigabytes; the shipped worlds/obstacles.yaml loads.
#include "obstacle_sections.hpp"
#include "world_errors.hpp"
#include "world_loader.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace troupe;

namespace {

const std::string kBase = R"(name: t
arena: {width_m: 10, height_m: 10}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 10}
robots: [{name: a, x_m: 2, y_m: 2}]
pucks: {list: [{x_m: 5, y_m: 8, colour: red}]}
)";

const std::string kKinds = R"(object_kinds:
  - {name: crate, shape: box, size_m: [0.4, 0.3], mass_kg: 5, colour: 0xFFFF00}
  - {name: barrel, shape: disc, radius_m: 0.2, mass_kg: 3, friction: 0.6, floor_damping_per_s: 2}
)";

void expect_error(const std::string& text, const std::string& where, const std::string& what) {
    test::expect_world_error(text, where, what);
}

}  // namespace

TEST(ObstacleSections, AGoodFileLoadsAsWritten) {
    const WorldDef w = load_world_text(kBase + kKinds + R"(obstacles:
  - {polygon: [[4, 4], [6, 4], [5, 4.5], [6, 6], [4, 6]]}
  - {circle: [8, 2], radius_m: 0.3}
objects:
  - {kind: crate, x_m: 3, y_m: 2, heading_deg: 90}
  - {kind: barrel, x_m: 8, y_m: 8}
homes:
  - {x_min_m: 9, x_max_m: 10, y_min_m: 0, y_max_m: 10}
)", "good.yaml");
    ASSERT_EQ(w.obstacles.size(), 2u);
    EXPECT_EQ(w.obstacles[0].shape, ObstacleDef::Shape::Polygon);
    EXPECT_EQ(w.obstacles[0].vertices.size(), 5u);
    EXPECT_EQ(w.obstacles[1].shape, ObstacleDef::Shape::Circle);
    EXPECT_DOUBLE_EQ(w.obstacles[1].radius_m, 0.3);
    ASSERT_EQ(w.object_kinds.size(), 2u);
    EXPECT_EQ(w.object_kinds[0].shape, ObjectKindDef::Shape::Box);
    EXPECT_DOUBLE_EQ(w.object_kinds[0].length_m, 0.4);
    EXPECT_DOUBLE_EQ(w.object_kinds[0].width_m, 0.3);
    EXPECT_EQ(w.object_kinds[0].colour_rgb, 0xFFFF00);
    EXPECT_DOUBLE_EQ(w.object_kinds[0].friction, 0.3);  // the default
    EXPECT_EQ(w.object_kinds[1].shape, ObjectKindDef::Shape::Disc);
    EXPECT_DOUBLE_EQ(w.object_kinds[1].friction, 0.6);
    EXPECT_DOUBLE_EQ(w.object_kinds[1].floor_damping_per_s, 2.0);
    EXPECT_FALSE(w.object_kinds[1].colour_rgb.has_value());
    ASSERT_EQ(w.objects.size(), 2u);
    EXPECT_EQ(w.objects[1].kind, 1);
    EXPECT_NEAR(w.objects[0].start.yaw_rad, kPi / 2, 1e-12);
    ASSERT_EQ(w.homes.size(), 1u);
    EXPECT_TRUE(w.in_a_home(9.5, 5));
    EXPECT_TRUE(w.in_a_home(0.5, 5));
    EXPECT_FALSE(w.in_a_home(5, 5));
}

TEST(ObstacleSections, DegeneratePolygons) {
    expect_error(kBase + "obstacles: [{polygon: [[4, 4], [6, 4]]}]\n", "bad.yaml:6:23: obstacles[0].polygon", "at least 3");
    expect_error(kBase + "obstacles: [{polygon: [[4, 4], [5, 5], [6, 6]]}]\n", "obstacles[0].polygon", "zero area");
    expect_error(kBase + "obstacles: [{polygon: [[4, 4], [6, 6], [6, 4], [4, 5]]}]\n", "obstacles[0].polygon", "crosses itself");
    expect_error(kBase + "obstacles: [{polygon: [[4, 4], [4, 4.001], [6, 4], [5, 6]]}]\n", "obstacles[0].polygon[1]", "at least 0.01 m");
    expect_error(kBase + "obstacles: [{polygon: [[4, 4], [6, 4], [5, oops]]}]\n", "obstacles[0].polygon[2][1]", "must be a number");
    expect_error(kBase + "obstacles: [{polygon: [4, 4, 6]}]\n", "obstacles[0].polygon[0]", "pair");
}

TEST(ObstacleSections, BadCircles) {
    expect_error(kBase + "obstacles: [{circle: [5, 5], radius_m: 0}]\n", "bad.yaml:6:40: obstacles[0].radius_m", "must be > 0");
    expect_error(kBase + "obstacles: [{circle: [5, 5]}]\n", "obstacles[0].radius_m", "missing");
    expect_error(kBase + "obstacles: [{circle: [5, 5], polygon: [[1, 1], [2, 1], [1, 2]]}]\n", "obstacles[0]", "either polygon or circle");
    expect_error(kBase + "obstacles: [{square: [5, 5]}]\n", "obstacles[0].square", "unknown key");
}

TEST(ObstacleSections, ObstaclesAndObjectsOutsideTheArena) {
    expect_error(kBase + "obstacles: [{polygon: [[4, 4], [12, 4], [5, 6]]}]\n", "obstacles[0].polygon[1]", "outside the 10 x 10 m arena");
    expect_error(kBase + "obstacles: [{circle: [9.9, 5], radius_m: 0.3}]\n", "obstacles[0]", "outside");
    expect_error(kBase + kKinds + "objects: [{kind: crate, x_m: 9.9, y_m: 5}]\n", "objects[0]", "reaches outside");
    expect_error(kBase + kKinds + "objects: [{kind: barrel, x_m: 5, y_m: 0.1}]\n", "objects[0]", "reaches outside");
}

TEST(ObstacleSections, AnObjectOnARobotOrAPuckOrAnotherObject) {
    expect_error(kBase + kKinds + "objects: [{kind: crate, x_m: 2.3, y_m: 2}]\n", "bad.yaml:9:11: objects[0] (a crate)", "overlaps robots[0] (a)");
    expect_error(kBase + kKinds + "objects: [{kind: barrel, x_m: 5.2, y_m: 8}]\n", "objects[0] (a barrel)", "overlaps pucks[0]");
    expect_error(kBase + kKinds + "objects: [{kind: crate, x_m: 5, y_m: 5}, {kind: crate, x_m: 5.3, y_m: 5.1, heading_deg: 45}]\n",
                 "objects[1] (a crate)", "overlaps objects[0]");
    // A box turned so its corner misses the robot beside it loads: the check is of the box, not a disc around it.
    EXPECT_EQ(test::world_error_of(kBase + kKinds + "objects: [{kind: crate, x_m: 2.4, y_m: 2}]\n"), "");
}

TEST(ObstacleSections, BadKinds) {
    expect_error(kBase + kKinds + "objects: [{kind: piano, x_m: 5, y_m: 5}]\n", "objects[0].kind", "no object kind named 'piano'");
    expect_error(kBase + "object_kinds: [{name: c, shape: box, size_m: [1, 1]}, {name: c, shape: disc, radius_m: 1}]\n",
                 "object_kinds[1].name", "'c' is used twice");
    expect_error(kBase + "object_kinds: [{name: c, shape: box, size_m: [1, 1], colour: yellow}]\n", "object_kinds[0].colour", "0xRRGGBB");
    expect_error(kBase + "object_kinds: [{name: c, shape: box, size_m: [1, 1], colour: 0x1000000}]\n", "object_kinds[0].colour", "0xRRGGBB");
    expect_error(kBase + "object_kinds: [{name: c, shape: box, size_m: [1, 1], mass_kg: 0}]\n", "bad.yaml:6:63: object_kinds[0].mass_kg", "must be > 0");
    expect_error(kBase + "object_kinds: [{name: c, shape: box, size_m: [1, 1], mass_kg: -2}]\n", "object_kinds[0].mass_kg", "must be > 0");
    expect_error(kBase + "object_kinds: [{name: c, shape: box, size_m: [1, 1], friction: 2}]\n", "object_kinds[0].friction", "from 0 to 1");
    expect_error(kBase + "object_kinds: [{name: c, shape: triangle}]\n", "object_kinds[0].shape", "box or disc");
    expect_error(kBase + "object_kinds: [{name: c, shape: box}]\n", "object_kinds[0].size_m", "missing");
    expect_error(kBase + "object_kinds: [{name: c, shape: box, size_m: [0, 1]}]\n", "object_kinds[0].size_m", "0.01 to 100");
    expect_error(kBase + "object_kinds: [{name: c, shape: disc}]\n", "object_kinds[0].radius_m", "missing");
    expect_error(kBase + "object_kinds: [{name: c, shape: disc, radius_m: 0.2, size_m: [1, 1]}]\n", "object_kinds[0].size_m", "goes with shape box");
    expect_error(kBase + "object_kinds: [{name: 'c d', shape: disc, radius_m: 0.2}]\n", "object_kinds[0].name", "letters, digits");
    expect_error(kBase + "objects: [{kind: crate, x_m: 5, y_m: 5}]\n", "objects", "no object_kinds");
}

TEST(ObstacleSections, BadHomes) {
    expect_error(kBase + "homes: [{x_min_m: 9, x_max_m: 11, y_min_m: 0, y_max_m: 1}]\n", "homes[0]", "inside the 10 x 10 m arena");
    expect_error(kBase + "homes: [{x_min_m: 9, x_max_m: 8, y_min_m: 0, y_max_m: 1}]\n", "homes[0]", "x_max_m must be greater");
    expect_error(kBase + "homes: [{x_min_m: 9, x_max_m: 10, y_min_m: 0}]\n", "homes[0].y_max_m", "missing");
}

TEST(ObstacleSections, CountsAreBounded) {
    auto ring = [](int n) {
        std::string out = "[";
        for (int i = 0; i < n; ++i) {
            const double a = 2 * kPi * i / n;
            out += std::string(i ? ", " : "") + "[" + std::to_string(5 + 0.5 * std::cos(a)) + ", " + std::to_string(5 + 0.5 * std::sin(a)) + "]";
        }
        return out + "]";
    };
    // Aliases repeat one polygon of 256 vertices 257 times: 65,792 vertices, past the bound.
    std::string text = kBase + "obstacles: [&p {polygon: " + ring(256) + "}";
    for (int i = 0; i < 256; ++i) text += ", *p";
    expect_error(text + "]\n", "obstacles[256].polygon", "at most 65536 vertices together");
    expect_error(kBase + "obstacles: [{polygon: " + ring(257) + "}]\n", "obstacles[0].polygon", "at most 256");
    std::string objects = kBase + kKinds + "objects: [&b {kind: barrel, x_m: 5, y_m: 5}";
    for (int i = 0; i < 65536; ++i) objects += ", *b";
    expect_error(objects + "]\n", "objects", "at most 65536 objects");
}

TEST(ObstacleSections, TheShippedObstaclesWorldLoads) {
    const WorldDef w = load_world_file(std::string(TROUPE_SOURCE_DIR) + "/worlds/obstacles.yaml");
    EXPECT_GE(w.obstacles.size(), 3u);
    EXPECT_GE(w.objects.size(), 3u);
    EXPECT_EQ(w.homes.size(), 1u);
    EXPECT_EQ(w.robots.size(), 4u);
}

// A body may not start on a static obstacle: inside a polygon, touching its
// edge, or on a circle; a movable object counts as the disc that holds it.
TEST(ObstacleSections, ABodyOnAnObstacle) {
    expect_error(kBase + "obstacles: [{polygon: [[1.5, 1.5], [3, 1.5], [3, 3], [1.5, 3]]}]\n", "robots[0] (a)",
                 "at (2, 2) overlaps obstacles[0]");
    expect_error(kBase + "obstacles: [{polygon: [[2.1, 1], [4, 1], [4, 3], [2.1, 3]]}]\n", "robots[0] (a)", "overlaps obstacles[0]");  // its edge 0.1 m from the centre
    expect_error(kBase + "obstacles: [{circle: [3, 3], radius_m: 0.5}, {circle: [5.2, 8], radius_m: 0.2}]\n", "pucks[0]",
                 "overlaps obstacles[1]");
    expect_error(kBase + kKinds + "obstacles: [{circle: [7, 7], radius_m: 0.5}]\nobjects: [{kind: crate, x_m: 7, y_m: 7.6}]\n",
                 "objects[0] (a crate)", "overlaps obstacles[0]");
    // Beside an obstacle, clear of it: loads.
    EXPECT_EQ(test::world_error_of(kBase + "obstacles: [{polygon: [[2.3, 1], [4, 1], [4, 3]]}, {circle: [5, 7], radius_m: 0.5}]\n"), "");
}
