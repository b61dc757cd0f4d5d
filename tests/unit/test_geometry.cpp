#include "geometry.hpp"
#include "rng.hpp"

#include <cstring>
#include <vector>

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

namespace {
// The forms these functions had before they were made faster: the new ones must give the same doubles.
double wrap_angle_by_fmod(double a) {
    a = std::fmod(a + kPi, 2.0 * kPi);
    if (a <= 0.0) a += 2.0 * kPi;
    return a - kPi;
}
double ray_box_inside_branching(const Vec2& o, const Vec2& dir, double w, double h) {
    double t = kNoHit;
    if (dir.x() > 1e-12) t = std::min(t, (w - o.x()) / dir.x());
    else if (dir.x() < -1e-12) t = std::min(t, -o.x() / dir.x());
    if (dir.y() > 1e-12) t = std::min(t, (h - o.y()) / dir.y());
    else if (dir.y() < -1e-12) t = std::min(t, -o.y() / dir.y());
    return std::max(0.0, t);
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST(Geometry, WrapAngleGivesFmodsDoubleBitForBit) {
    Stream s(5, "wrap");
    std::vector<double> angles{0.0, -0.0, kPi, -kPi, 2 * kPi, -2 * kPi, 3 * kPi, -3 * kPi, 4 * kPi, -4 * kPi, 1e-300, -1e-300,
                               std::nextafter(kPi, 0.0), std::nextafter(-kPi, 0.0), std::nextafter(3 * kPi, 0.0),
                               std::nextafter(3 * kPi, 10.0), 1e6, -1e6, 123.456};
    for (int k = 0; k < 200000; ++k) angles.push_back(s.uniform(-14.0, 14.0));
    for (int k = 0; k < 2000; ++k) angles.push_back(s.uniform(-1e4, 1e4));
    for (const double a : angles) ASSERT_TRUE(same_bits(wrap_angle(a), wrap_angle_by_fmod(a))) << std::hexfloat << a;
    EXPECT_TRUE(std::isnan(wrap_angle(std::nan(""))));
}

TEST(Geometry, RayBoxInsideGivesTheBranchingFormsDoubleBitForBit) {
    Stream s(6, "box");
    const double w = 8.75, h = 6.5;
    std::vector<Vec2> dirs{{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1e-13, 1}, {-1e-13, -1}, {1, 1e-13}, {1e-12, 1}, {-1e-12, 1}};
    for (int k = 0; k < 100000; ++k) {
        const double a = s.uniform(-kPi, kPi);
        dirs.push_back({std::cos(a), std::sin(a)});
    }
    for (const Vec2& d : dirs) {
        for (const Vec2& o : {Vec2{s.uniform(0, w), s.uniform(0, h)}, Vec2{0, 0}, Vec2{w, h}, Vec2{0, h}, Vec2{w, 0}})
            ASSERT_TRUE(same_bits(ray_box_inside(o, d, w, h), ray_box_inside_branching(o, d, w, h)))
                << o.transpose() << " / " << d.transpose();
    }
    // The batch form (two beams at a time where the processor can), odd counts included.
    for (const Vec2& o : {Vec2{s.uniform(0, w), s.uniform(0, h)}, Vec2{0, 0}, Vec2{w, h}, Vec2{1e-9, h - 1e-9}}) {
        std::vector<double> batch(dirs.size());
        for (const int n : {0, 1, 2, 7, static_cast<int>(dirs.size())}) {
            ray_box_inside_each(o, dirs.data(), n, w, h, batch.data());
            for (int k = 0; k < n; ++k)
                ASSERT_TRUE(same_bits(batch[static_cast<std::size_t>(k)], ray_box_inside_branching(o, dirs[static_cast<std::size_t>(k)], w, h)))
                    << o.transpose() << " / " << dirs[static_cast<std::size_t>(k)].transpose();
        }
    }
}

// rough_bearing bounds which beams can meet a disc; its error must stay within the
// bound the laser widens its windows by, in every octant and at every scale.
TEST(Geometry, RoughBearingIsAtan2WithinItsStatedError) {
    double worst = 0.0;
    for (const double scale : {1e-6, 0.3, 1.0, 7.5, 1e4})
        for (int i = 0; i <= 200000; ++i) {
            const double a = -kPi + 2 * kPi * i / 200000;
            const double y = scale * std::sin(a), x = scale * std::cos(a);
            const double err = std::abs(wrap_angle(rough_bearing(y, x) - std::atan2(y, x)));
            worst = std::max(worst, err);
        }
    EXPECT_LE(worst, kRoughBearingErrorRad);
    EXPECT_GT(worst, kRoughBearingErrorRad / 4);  // the bound is the polynomial's, not loose by orders
    EXPECT_EQ(rough_bearing(0.0, 0.0), 0.0);
    EXPECT_EQ(rough_bearing(0.0, 2.0), 0.0);
    EXPECT_DOUBLE_EQ(rough_bearing(1.0, 0.0), kPi / 2);
    EXPECT_DOUBLE_EQ(rough_bearing(0.0, -1.0), kPi);
}
