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
