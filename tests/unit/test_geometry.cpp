#include "geometry.hpp"
#include "rng.hpp"

#include <gtest/gtest.h>

using namespace troupe;

TEST(Geometry, RayHitsSegmentAtPerpendicularDistance) {
    const Segment wall{{5, -1}, {5, 1}};
    EXPECT_DOUBLE_EQ(ray_segment({0, 0}, {1, 0}, wall), 5.0);
    EXPECT_EQ(ray_segment({0, 0}, {-1, 0}, wall), kNoHit);
    EXPECT_EQ(ray_segment({0, 0}, {0, 1}, wall), kNoHit);
}

TEST(Geometry, RayHitsDiscAtNearSurface) {
    EXPECT_NEAR(ray_disc({0, 0}, {1, 0}, {3, 0}, 0.5), 2.5, 1e-12);
    EXPECT_EQ(ray_disc({0, 0}, {0, 1}, {3, 0}, 0.5), kNoHit);
    EXPECT_EQ(ray_disc({0, 0}, {1, 0}, {-3, 0}, 0.5), kNoHit);
    EXPECT_EQ(ray_disc({3, 0.1}, {1, 0}, {3, 0}, 0.5), 0.0);  // inside
}

TEST(Geometry, WrapAngleStaysInHalfOpenInterval) {
    EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
    EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
    EXPECT_NEAR(wrap_angle(0.5), 0.5, 1e-12);
    EXPECT_NEAR(wrap_angle(-2 * kPi - 0.5), -0.5, 1e-12);
}

TEST(Geometry, PoseFramesRoundTrip) {
    const Pose2 p{1, 2, kPi / 2};
    const Vec2 w = p.to_world({1, 0});
    EXPECT_NEAR(w.x(), 1, 1e-12);
    EXPECT_NEAR(w.y(), 3, 1e-12);
    const Vec2 l = p.to_local(w);
    EXPECT_NEAR(l.x(), 1, 1e-12);
    EXPECT_NEAR(l.y(), 0, 1e-12);
}

TEST(Rng, SameSeedAndNameGiveSameStreamOthersDiffer) {
    Stream a(42, "robot0/walk"), b(42, "robot0/walk"), c(42, "robot1/walk"), d(43, "robot0/walk");
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    EXPECT_NE(x, c.next_u64());
    EXPECT_NE(x, d.next_u64());
}

TEST(Rng, UniformMeanAndBounds) {
    Stream s(7, "test");
    double sum = 0;
    for (int i = 0; i < 100000; ++i) {
        const double u = s.uniform(-20, 20);
        ASSERT_GE(u, -20);
        ASSERT_LT(u, 20);
        sum += u;
    }
    EXPECT_NEAR(sum / 100000, 0.0, 0.2);
}
