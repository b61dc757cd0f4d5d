// What troupe-view's Scene makes of snapshots off the wire (tools/viewer/scene.hpp).
#include "scene.hpp"

#include <troupe_lcm/world_snapshot_t.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace {

std::vector<std::uint8_t> snapshot(std::int64_t step) {
    troupe_lcm::world_snapshot_t m{};
    m.header.trial_id = 7;
    m.header.step = step;
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    return bytes;
}

}  // namespace

// Found by fuzz_viewer_messages: a snapshot claiming a step near INT64_MIN made the
// rate computation overflow (undefined behaviour) on the next snapshot.
TEST(ViewerScene, ASnapshotWithANegativeStepIsRefusedAndTheRateStaysFinite) {
    troupe::view::Scene scene("TROUPE");
    const auto bad = snapshot(std::numeric_limits<std::int64_t>::min() + 5);
    EXPECT_FALSE(scene.take("TROUPE/WORLD", bad.data(), bad.size(), 0.0));
    const auto a = snapshot(0), b = snapshot(100);
    EXPECT_TRUE(scene.take("TROUPE/WORLD", a.data(), a.size(), 1.0));
    EXPECT_TRUE(scene.take("TROUPE/WORLD", b.data(), b.size(), 3.0));
    EXPECT_TRUE(std::isfinite(scene.steps_per_s()));
    EXPECT_DOUBLE_EQ(scene.steps_per_s(), 50.0);
}

// A flood of DATA on 20,000 made-up robot names once kept a buffer per name for good.
TEST(ViewerScene, RobotsOutsideTheTrialAreIgnoredAndCounted) {
    troupe::view::Scene scene("TROUPE");
    const std::vector<std::uint8_t> bytes(200, 1);
    for (int i = 0; i < 20000; ++i) scene.take("TROUPE/r" + std::to_string(i) + "/DATA", bytes.data(), bytes.size(), 0.0);
    EXPECT_EQ(scene.robots_kept(), troupe::view::kMaxRobotsBeforeGeometry);
    EXPECT_EQ(scene.ignored_robot_messages(), 20000u - troupe::view::kMaxRobotsBeforeGeometry);

    troupe_lcm::world_geometry_t g{};
    g.header.trial_id = 7;
    g.robots_count = 2;
    g.robot_names = {"r5", "alpha"};
    g.robot_models = {0, 0};  // every array a count sizes must be filled before encoding
    std::vector<std::uint8_t> geometry(static_cast<std::size_t>(g.getEncodedSize()));
    g.encode(geometry.data(), 0, static_cast<int>(geometry.size()));
    ASSERT_TRUE(scene.take("TROUPE/GEOMETRY", geometry.data(), geometry.size(), 0.0));
    EXPECT_EQ(scene.robots_kept(), 1u);  // r5's, of the trial's robots
    EXPECT_TRUE(scene.take("TROUPE/alpha/STATE", bytes.data(), bytes.size(), 0.0));
    EXPECT_FALSE(scene.take("TROUPE/r20001/DATA", bytes.data(), bytes.size(), 0.0));
    EXPECT_EQ(scene.robots_kept(), 2u);
    EXPECT_EQ(scene.ignored_robot_messages(), 20001u - troupe::view::kMaxRobotsBeforeGeometry);
}
