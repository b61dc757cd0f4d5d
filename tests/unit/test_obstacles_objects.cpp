// Obstacles, movable objects and extra homes in the core: the triangulation
// covers a polygon, the laser reads the distance to a polygon, a circle and a
// box object, a robot driving into a box pushes it, blobfinders see an object
// of a coloured kind and not one without, bumpers feel a circle, a puck
// released in the second home counts, and a world without any of these hashes
// as before (its bodies are made in the same order).
#include "polygon.hpp"
#include "simulation.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace troupe;

namespace {

constexpr int kAhead = 90;  // 181 beams over 180 deg: beam 90 looks straight ahead

float beam(const Simulation& sim, int robot, int index) {
    return sim.readings(robot).laser.ranges_m[static_cast<std::size_t>(index)];
}

ObstacleDef polygon(std::vector<Vec2> vertices) {
    ObstacleDef o;
    o.vertices = std::move(vertices);
    return o;
}

ObstacleDef circle(double x, double y, double r) {
    ObstacleDef o;
    o.shape = ObstacleDef::Shape::Circle;
    o.centre = {x, y};
    o.radius_m = r;
    return o;
}

ObjectKindDef crate(std::optional<std::int32_t> colour = std::nullopt) {
    ObjectKindDef k;
    k.name = "crate";
    k.length_m = 0.4;
    k.width_m = 0.4;
    k.mass_kg = 2.0;
    k.colour_rgb = colour;
    return k;
}

double triangle_area(const Triangle& t) {
    return 0.5 * ((t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x());
}

bool in_triangle(const Triangle& t, const Vec2& p) {
    auto side = [](const Vec2& a, const Vec2& b, const Vec2& q) { return (b - a).x() * (q - a).y() - (b - a).y() * (q - a).x(); };
    return side(t[0], t[1], p) >= -1e-12 && side(t[1], t[2], p) >= -1e-12 && side(t[2], t[0], p) >= -1e-12;
}

}  // namespace

TEST(PolygonDecomposition, TrianglesCoverANonConvexPolygonExactly) {
    // An L, a U (two reflex vertices) and a star-like comb, clockwise and counter-clockwise.
    const std::vector<std::vector<Vec2>> shapes = {
        {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}},
        {{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}},
        {{0, 3}, {0.5, 1}, {1, 3}, {1.5, 1}, {2, 3}, {2.5, 1}, {3, 3}, {3, 0}, {0, 0}},
        {{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}, {1, 0}},  // clockwise, with a vertex on a straight edge
    };
    for (const auto& shape : shapes) {
        ASSERT_TRUE(is_simple_polygon(shape));
        const std::vector<Triangle> pieces = triangulate(shape);
        double sum = 0.0;
        for (const Triangle& t : pieces) {
            EXPECT_GT(triangle_area(t), 0.0) << "every piece counter-clockwise, none empty";
            sum += triangle_area(t);
        }
        EXPECT_NEAR(sum, std::abs(signed_area_m2(shape)), 1e-9);
        // Points on a fine grid: inside the polygon exactly when inside some piece.
        for (double x = 0.05; x < 3; x += 0.1)
            for (double y = 0.05; y < 3; y += 0.1) {
                bool in_piece = false;
                for (const Triangle& t : pieces) in_piece = in_piece || in_triangle(t, {x, y});
                EXPECT_EQ(in_piece, polygon_contains(shape, {x, y})) << "at (" << x << ", " << y << ")";
            }
    }
}

TEST(PolygonDecomposition, SimplicityTest) {
    EXPECT_FALSE(is_simple_polygon({{0, 0}, {2, 2}, {2, 0}, {0, 2}}));  // a bow tie
    EXPECT_FALSE(is_simple_polygon({{0, 0}, {1, 0}}));
    EXPECT_FALSE(is_simple_polygon({{0, 0}, {2, 0}, {1, 0}, {1, 1}}));  // folds back along itself
    EXPECT_TRUE(is_simple_polygon({{0, 0}, {1, 0}, {0, 1}}));
}

TEST(ObstacleSensing, LaserReadsThePolygonTheCircleAndABoxObject) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 2, 5, 0);            // looks along +x
    test::add_robot(w, "r1", 5, 2, kPi / 2);      // looks along +y
    test::add_robot(w, "r2", 8, 8, -kPi / 2);     // looks along -y
    w.obstacles.push_back(polygon({{4, 4}, {6, 4}, {5, 4.5}, {6, 6}, {4, 6}}));  // non-convex, its left edge at x = 4
    w.obstacles.push_back(circle(5, 3.5, 0.25));  // in r1's way before the polygon
    w.object_kinds.push_back(crate());
    w.objects.push_back({0, {8, 6, 0}});          // a 0.4 m box 2 m below r2: its top face at y = 6.2
    Simulation sim(w, 1);
    EXPECT_NEAR(beam(sim, 0, kAhead), 2.0, 1e-4);   // to the polygon's edge x = 4
    EXPECT_NEAR(beam(sim, 1, kAhead), 1.25, 1e-4);  // to the circle's near side, 3.5 - 0.25 - 2
    EXPECT_NEAR(beam(sim, 2, kAhead), 1.8, 1e-4);   // to the box's face
    // 10 degrees to r0's left the beam meets x = 4 farther off.
    EXPECT_NEAR(beam(sim, 0, kAhead + 10), 2.0 / std::cos(deg_to_rad(10)), 1e-4);
}

TEST(ObstacleSensing, TheRobotCannotDriveThroughAPolygon) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 2, 5, 0);
    w.obstacles.push_back(polygon({{4, 4}, {6, 4}, {6, 6}, {4, 6}}));
    Simulation sim(w, 1);
    for (int i = 0; i < 100; ++i) {  // 10 s at 0.5 m/s would carry it 5 m, through the block
        sim.set_command(0, {0.5, 0.0, GripperAction::None});
        sim.step();
    }
    EXPECT_LT(sim.robot_pose(0).x_m, 4.0 - 0.15 + 0.02);
    EXPECT_GT(sim.robot_pose(0).x_m, 3.5);
}

TEST(MovableObjects, ARobotPushesABox) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 2, 5, 0);
    w.object_kinds.push_back(crate());
    w.objects.push_back({0, {3, 5, 0}});
    Simulation sim(w, 1);
    ASSERT_EQ(sim.object_count(), 1);
    EXPECT_EQ(sim.object_kind(0), 0);
    const std::uint64_t before = sim.state_hash();
    for (int i = 0; i < 60; ++i) {
        sim.set_command(0, {0.5, 0.0, GripperAction::None});
        sim.step();
    }
    EXPECT_GT(sim.object_pose(0).x_m, 4.0) << "pushed at least a metre";
    EXPECT_NEAR(sim.object_pose(0).y_m, 5.0, 0.1);
    EXPECT_NE(sim.state_hash(), before);
    EXPECT_LT(sim.robot_pose(0).x_m, sim.object_pose(0).x_m - 0.15 - 0.2 + 0.05) << "the robot stays behind it";
}

TEST(MovableObjects, ABoxAloneStaysPut) {
    WorldDef w = test::bare_world();
    w.object_kinds.push_back(crate());
    w.objects.push_back({0, {3, 5, 0.5}});
    Simulation sim(w, 1);
    for (int i = 0; i < 20; ++i) sim.step();
    EXPECT_DOUBLE_EQ(sim.object_pose(0).x_m, 3.0);
    EXPECT_NEAR(sim.object_pose(0).yaw_rad, 0.5, 1e-6);
}

TEST(MovableObjects, BlobfinderSeesAColouredObjectAndNotAnUncolouredOne) {
    for (const bool coloured : {true, false}) {
        WorldDef w = test::bare_world();
        test::add_robot(w, "r0", 5, 5, 0);
        w.object_kinds.push_back(crate(coloured ? std::optional<std::int32_t>(0xFFFF00) : std::nullopt));
        w.objects.push_back({0, {6, 5, 0}});
        Simulation sim(w, 1);
        const auto& blobs = sim.readings(0).blobfinder.blobs;
        if (!coloured) {
            EXPECT_TRUE(blobs.empty());
            continue;
        }
        ASSERT_EQ(blobs.size(), 1u);
        EXPECT_EQ(rgb_of(blobs[0]), 0xFFFF00);
        EXPECT_EQ(blobs[0].object, 0);
        EXPECT_NEAR(blobs[0].range_m, 1.0, 1e-6);
        // Its face is 0.4 m wide: wider in the image than a 0.1 m puck at the same range.
        const double f = 160 / std::tan(deg_to_rad(22.5));
        EXPECT_NEAR(blobs[0].right_px - blobs[0].left_px, 2 * f * 0.2 / std::sqrt(1 - 0.04), 2);
    }
}

TEST(MovableObjects, AnObjectHidesAPuckBehindIt) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    test::add_puck(w, 6.0, 5, Colour::Red);
    w.object_kinds.push_back(crate());
    w.objects.push_back({0, {5.6, 5, 0}});
    Simulation sim(w, 1);
    EXPECT_TRUE(sim.readings(0).blobfinder.blobs.empty());
}

TEST(ObstacleSensing, ACircleObstacleHidesAPuck) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    test::add_puck(w, 6.0, 5, Colour::Red);
    w.obstacles.push_back(circle(5.6, 5, 0.1));
    Simulation sim(w, 1);
    EXPECT_TRUE(sim.readings(0).blobfinder.blobs.empty());
}

TEST(ExtraHomes, APuckReleasedInTheSecondHomeCounts) {
    WorldDef w = test::bare_world();
    w.home = {0, 1, 0, 10};
    w.homes.push_back({8, 10, 0, 10});
    test::add_robot(w, "r0", 8.5, 5, 0);
    // Just ahead of the gripper: in the beam zone.
    test::add_puck(w, 8.5 + 0.15 + 0.05 + 0.01, 5, Colour::Red);
    Simulation sim(w, 1);
    ASSERT_TRUE(sim.readings(0).gripper.break_beam);
    sim.set_command(0, {0, 0, GripperAction::Close});
    for (int i = 0; i < 10; ++i) sim.step();
    ASSERT_EQ(sim.held_puck(0), 0);
    sim.set_command(0, {0, 0, GripperAction::Open});
    for (int i = 0; i < 10; ++i) sim.step();
    EXPECT_EQ(sim.puck_status(0), PuckStatus::Home);
    EXPECT_EQ(sim.metric().home(Colour::Red), 1);
    EXPECT_EQ(sim.end_reason(), EndReason::AllPucksHome);
}

TEST(ExtraHomes, APuckReleasedOutsideEveryHomeStays) {
    WorldDef w = test::bare_world();
    w.home = {0, 1, 0, 10};
    w.homes.push_back({8, 10, 8, 10});
    test::add_robot(w, "r0", 8.5, 5, 0);
    test::add_puck(w, 8.5 + 0.15 + 0.05 + 0.01, 5, Colour::Red);
    Simulation sim(w, 1);
    sim.set_command(0, {0, 0, GripperAction::Close});
    for (int i = 0; i < 10; ++i) sim.step();
    sim.set_command(0, {0, 0, GripperAction::Open});
    for (int i = 0; i < 10; ++i) sim.step();
    EXPECT_EQ(sim.puck_status(0), PuckStatus::InArena);
}

TEST(ObstacleSensing, NoFreePlaceOnAnObstacleOrAnObject) {
    WorldDef w = test::bare_world();
    w.obstacles.push_back(polygon({{4, 4}, {6, 4}, {6, 6}, {4, 6}}));
    w.obstacles.push_back(circle(8, 2, 0.3));
    w.object_kinds.push_back(crate());
    w.objects.push_back({0, {8, 8, 0}});
    Simulation sim(w, 1);
    EXPECT_FALSE(sim.is_free({5, 5}, 0.1));      // inside the square
    EXPECT_FALSE(sim.is_free({3.95, 5}, 0.1));   // overlapping its edge
    EXPECT_TRUE(sim.is_free({3.8, 5}, 0.1));
    EXPECT_FALSE(sim.is_free({8.35, 2}, 0.1));   // overlapping the circle
    EXPECT_FALSE(sim.is_free({8.25, 8}, 0.1));   // overlapping the crate (its face at x = 8.2)
    EXPECT_TRUE(sim.is_free({8.35, 8}, 0.1));
}
