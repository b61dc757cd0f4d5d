// The blobfinder: field-of-view edge, range limit, occlusion by robots and
// nearer pucks, the carried puck, and blob geometry in the image.
#include "simulation.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace troupe;

namespace {
const BlobfinderData& blobs(const Simulation& sim) { return sim.readings(0).blobfinder; }

WorldDef world_with_puck_at(double range_m, double bearing_deg) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    const double b = deg_to_rad(bearing_deg);
    test::add_puck(w, 5 + range_m * std::cos(b), 5 + range_m * std::sin(b), Colour::Green);
    return w;
}
}  // namespace

TEST(Blobfinder, PuckStraightAheadIsOneCentredBlob) {
    Simulation sim(world_with_puck_at(1.0, 0), 1);
    ASSERT_EQ(blobs(sim).blobs.size(), 1u);
    const Blob& b = blobs(sim).blobs[0];
    EXPECT_EQ(b.colour, Colour::Green);
    EXPECT_NEAR(b.range_m, 1.0, 1e-6);
    EXPECT_NEAR(b.bearing_rad, 0.0, 1e-6);
    EXPECT_NEAR(b.x_px, 160, 1);
    EXPECT_GT(b.area_px, 0);
    EXPECT_LE(b.left_px, b.x_px);
    EXPECT_GE(b.right_px, b.x_px);
    // Pinhole width: 2 * f * r / sqrt(d^2 - r^2), f = 160 / tan(22.5 deg).
    const double f = 160 / std::tan(deg_to_rad(22.5));
    EXPECT_NEAR(b.right_px - b.left_px, 2 * f * 0.05 / std::sqrt(1 - 0.0025), 2);
}

TEST(Blobfinder, LeftOfCentreIsLeftInTheImage) {
    Simulation sim(world_with_puck_at(1.0, 10), 1);
    ASSERT_EQ(blobs(sim).blobs.size(), 1u);
    EXPECT_LT(blobs(sim).blobs[0].x_px, 160);
    EXPECT_GT(blobs(sim).blobs[0].bearing_rad, 0);
}

TEST(Blobfinder, FieldOfViewEdge) {
    EXPECT_EQ(blobs(Simulation(world_with_puck_at(1.0, 22.0), 1)).blobs.size(), 1u);
    EXPECT_EQ(blobs(Simulation(world_with_puck_at(1.0, -22.0), 1)).blobs.size(), 1u);
    EXPECT_EQ(blobs(Simulation(world_with_puck_at(1.0, 23.0), 1)).blobs.size(), 0u);
    EXPECT_EQ(blobs(Simulation(world_with_puck_at(1.0, -23.0), 1)).blobs.size(), 0u);
}

TEST(Blobfinder, BeyondRangeIsNotSeen) {
    EXPECT_EQ(blobs(Simulation(world_with_puck_at(1.15, 0), 1)).blobs.size(), 1u);
    EXPECT_EQ(blobs(Simulation(world_with_puck_at(1.25, 0), 1)).blobs.size(), 0u);
}

TEST(Blobfinder, PuckBehindARobotIsHiddenUnlessOcclusionIsOff) {
    WorldDef w = world_with_puck_at(1.1, 0);
    test::add_robot(w, "r1", 5.6, 5, 0);
    EXPECT_EQ(blobs(Simulation(w, 1)).blobs.size(), 0u);
    w.camera.occlusion = false;
    EXPECT_EQ(blobs(Simulation(w, 1)).blobs.size(), 1u);
}

TEST(Blobfinder, NearerPuckHidesTheOneBehindIt) {
    WorldDef w = world_with_puck_at(1.0, 0);
    test::add_puck(w, 5.5, 5, Colour::Red);
    Simulation sim(w, 1);
    ASSERT_EQ(blobs(sim).blobs.size(), 1u);
    EXPECT_EQ(blobs(sim).blobs[0].colour, Colour::Red);
}

TEST(Blobfinder, BlobsComeNearestFirst) {
    WorldDef w = world_with_puck_at(1.0, 10);
    test::add_puck(w, 5.5, 5 - 0.1, Colour::Blue);
    Simulation sim(w, 1);
    ASSERT_EQ(blobs(sim).blobs.size(), 2u);
    EXPECT_EQ(blobs(sim).blobs[0].colour, Colour::Blue);
    EXPECT_LT(blobs(sim).blobs[0].range_m, blobs(sim).blobs[1].range_m);
}

TEST(Blobfinder, WallHidesPuck) {
    WorldDef w = world_with_puck_at(1.0, 0);
    w.walls.push_back({{5.5, 0}, {5.5, 10}});
    EXPECT_EQ(blobs(Simulation(w, 1)).blobs.size(), 0u);
}
