// What troupe-view's Scene makes of snapshots off the wire (tools/viewer/scene.hpp).
#include "scene.hpp"

#include <troupe_lcm/robot_data_t.hpp>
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

// Beacons reach the page with the geometry, and the selected robot's fiducial readings with its frame.
TEST(ViewerScene, BeaconsAndTheSelectedRobotsFiducialReadingsReachThePage) {
    troupe::view::Scene scene("TROUPE");
    troupe_lcm::world_geometry_t g{};
    g.header.trial_id = 7;
    g.robots_count = 1;
    g.robot_names = {"a"};
    g.robot_models = {0};
    g.beacons_count = 2;
    g.beacon_ids = {7, 12};
    g.beacon_x_m = {1.5f, 2.0f};
    g.beacon_y_m = {0.5f, 3.0f};
    std::vector<std::uint8_t> geometry(static_cast<std::size_t>(g.getEncodedSize()));
    g.encode(geometry.data(), 0, static_cast<int>(geometry.size()));
    ASSERT_TRUE(scene.take("TROUPE/GEOMETRY", geometry.data(), geometry.size(), 0.0));
    const nlohmann::json beacons = scene.geometry_json()["beacons"];
    ASSERT_EQ(beacons.size(), 2u);
    EXPECT_EQ(beacons[1][0], 12);
    EXPECT_DOUBLE_EQ(beacons[1][2].get<double>(), 3.0);

    troupe_lcm::robot_data_t d{};
    d.header = {7, 4, "a"};
    troupe_lcm::fiducial_data_t f{};
    f.items_count = 1;
    f.items.push_back({12, troupe_lcm::fiducial_item_t::KIND_BEACON, 2.5f, 0.5f, 0.0f});
    d.fiducials_count = 1;
    d.fiducials = {f};
    std::vector<std::uint8_t> data(static_cast<std::size_t>(d.getEncodedSize()));
    d.encode(data.data(), 0, static_cast<int>(data.size()));
    ASSERT_TRUE(scene.take("TROUPE/a/DATA", data.data(), data.size(), 0.0));
    const auto s = snapshot(4);
    ASSERT_TRUE(scene.take("TROUPE/WORLD", s.data(), s.size(), 0.0));
    troupe::view::FrameOptions options;
    options.selected = 0;
    const nlohmann::json items = scene.frame_json(options, false)["selected"]["readings"]["fiducials"];
    ASSERT_EQ(items.size(), 1u);
    ASSERT_EQ(items[0].size(), 1u);
    EXPECT_EQ(items[0][0]["id"], 12);
    EXPECT_EQ(items[0][0]["robot"], false);
    EXPECT_DOUBLE_EQ(items[0][0]["range_m"].get<double>(), 2.5);
}
