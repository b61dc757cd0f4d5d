// The fiducial finder and beacons outside the core: the world file (a good
// devices entry and beacons list, and each bad input refused with a message
// naming its key), the docs' keys table, the wire (encode_readings, then the
// C++ proxies of readings_from) and the geometry viewers draw beacons from.
#include "world_errors.hpp"
#include "device_proxies.hpp"
#include "devices/fiducial.hpp"
#include "lcm_codec.hpp"
#include "simulation.hpp"
#include "world_loader.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace troupe;

namespace {

const std::string kWorld = R"(name: t
arena: {width_m: 6, height_m: 6}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}
)";

const std::string kFinderModel = R"(robot_models:
  - name: finder
    devices:
      - {type: fiducial, pose: [0.1, 0, 0], min_range_m: 0.5, max_range_m: 4, fov_deg: 120, occlusion: false,
         range_noise_sd_m: 0.01, bearing_noise_sd_deg: 1}
)";

void expect_error(const std::string& text, const std::string& where, const std::string& what) {
    test::expect_world_error(text, where, what);
}

std::string device(const std::string& entry) {
    return kWorld + "robot_models:\n  - name: finder\n    devices:\n      - " + entry + "\n";
}

}  // namespace

TEST(FiducialLoader, ADevicesEntryBeaconsAndFiducialIds) {
    const WorldDef w = load_world_text(kWorld + kFinderModel + R"(robots:
  - {name: a, x_m: 2, y_m: 2, model: finder}
  - {name: b, x_m: 4, y_m: 2, fiducial_id: 40}
  - {name: c, x_m: 4, y_m: 4}
beacons:
  - {id: 7, x_m: 5.5, y_m: 1}
  - {id: 3, x_m: 0, y_m: 6}
)", "good.yaml");
    ASSERT_EQ(w.robot_models.size(), 1u);
    ASSERT_EQ(w.robot_models[0].devices.fiducials.size(), 1u);
    const FiducialDef& f = w.robot_models[0].devices.fiducials[0];
    EXPECT_DOUBLE_EQ(f.min_range_m, 0.5);
    EXPECT_DOUBLE_EQ(f.max_range_m, 4.0);
    EXPECT_DOUBLE_EQ(f.fov_deg, 120.0);
    EXPECT_FALSE(f.occlusion);
    EXPECT_DOUBLE_EQ(f.range_noise_sd_m, 0.01);
    EXPECT_DOUBLE_EQ(f.bearing_noise_sd_deg, 1.0);
    EXPECT_DOUBLE_EQ(f.mount.x_m, 0.1);
    ASSERT_EQ(w.beacons.size(), 2u);
    EXPECT_EQ(w.beacons[0].id, 7);
    EXPECT_DOUBLE_EQ(w.beacons[0].x_m, 5.5);
    EXPECT_EQ(w.beacons[1].id, 3);  // on the arena's corner: inside
    EXPECT_EQ(fiducial_id_of(w.robots[0], 0), 1);
    EXPECT_EQ(fiducial_id_of(w.robots[1], 1), 40);
    EXPECT_EQ(fiducial_id_of(w.robots[2], 2), 3);
    // The defaults of an entry with no keys.
    const WorldDef d = load_world_text(device("{type: fiducial}"), "default.yaml");
    const FiducialDef& g = d.robot_models[0].devices.fiducials.at(0);
    EXPECT_DOUBLE_EQ(g.min_range_m, 0.0);
    EXPECT_DOUBLE_EQ(g.max_range_m, 5.0);
    EXPECT_DOUBLE_EQ(g.fov_deg, 180.0);
    EXPECT_TRUE(g.occlusion);
    EXPECT_FALSE(g.noisy());
}

TEST(FiducialLoader, BadDeviceEntriesNameTheKey) {
    expect_error(device("{type: fiducial, range_m: 3}"), "robot_models[0].devices[0].range_m", "unknown key");
    expect_error(device("{type: fiducial, max_range_m: 0}"), "robot_models[0].devices[0].max_range_m", "must be from 0.01 to 100 m");
    expect_error(device("{type: fiducial, fov_deg: 400}"), "robot_models[0].devices[0].fov_deg", "must be from 1 to 360 deg");
    expect_error(device("{type: fiducial, range_noise_sd_m: -1}"), "devices[0].range_noise_sd_m", "must be from 0");
    expect_error(device("{type: fiducial, bearing_noise_sd_deg: 200}"), "devices[0].bearing_noise_sd_deg", "must be from 0 to 180");
    expect_error(device("{type: fiducial, min_range_m: 3, max_range_m: 2}"), "devices[0].min_range_m", "less than max_range_m");
    expect_error(device("{type: fiducial, occlusion: maybe}"), "devices[0].occlusion", "true or false");
    expect_error(device("{type: fiducial, pose: [0, 0]}"), "devices[0].pose", "[x_m, y_m, yaw_deg]");
    expect_error(device("{type: fiducials}"), "devices[0].type", ", fiducial");  // the list of types names it
}

TEST(FiducialLoader, BadBeaconsNameTheBeacon) {
    expect_error(kWorld + "beacons: [{id: 7, x_m: 1, y_m: 1}, {id: 8, x_m: 2, y_m: 1}, {id: 7, x_m: 3, y_m: 1}]\n",
                 "beacons[2].id", "7 is used twice (beacons[0] has it)");
    expect_error(kWorld + "beacons: [{id: 1, x_m: 6.5, y_m: 1}]\n", "beacons[0]", "outside the 6 x 6 m arena");
    expect_error(kWorld + "beacons: [{id: 1, x_m: 1, y_m: -0.1}]\n", "beacons[0]", "outside");
    expect_error(kWorld + "beacons: [{id: 1, x_m: 1, y_m: 1, colour: red}]\n", "beacons[0].colour", "unknown key");
    expect_error(kWorld + "beacons: [{id: 0, x_m: 1, y_m: 1}]\n", "beacons[0].id", "from 1 to 2147483647");
    expect_error(kWorld + "beacons: [{id: 2.5, x_m: 1, y_m: 1}]\n", "beacons[0].id", "an integer");
    expect_error(kWorld + "beacons: [{x_m: 1, y_m: 1}]\n", "beacons[0].id", "missing");
    expect_error(kWorld + "beacons: [{id: 1, x_m: 1}]\n", "beacons[0]", "needs x_m and y_m");
    expect_error(kWorld + "beacons: {id: 1, x_m: 1, y_m: 1}\n", "beacons", "must be a list");
}

TEST(FiducialLoader, BadFiducialIdsNameTheRobot) {
    expect_error(kWorld + "robots: [{name: a, x_m: 2, y_m: 2, fiducial_id: -3}]\n", "robots[0].fiducial_id", "from 1");
    // b would be read as 1, which a has by default (index 0 + 1).
    expect_error(kWorld + "robots: [{name: a, x_m: 2, y_m: 2}, {name: b, x_m: 4, y_m: 2, fiducial_id: 1}]\n",
                 "robots[1].fiducial_id", "1 is also robots[0]'s (a)");
}

TEST(FiducialLoader, TheDocsListTheKeysAsTheTableHasThem) {
    std::ifstream in(std::string(TROUPE_SOURCE_DIR) + "/docs/DEVICES.md");
    const std::string docs(std::istreambuf_iterator<char>(in), {});
    std::istringstream rows(markdown_rows(fiducial_keys(), FiducialDef{}));
    int n = 0;
    for (std::string row; std::getline(rows, row); ++n)
        EXPECT_NE(docs.find(row), std::string::npos) << "docs/DEVICES.md lacks (or differs from) the row\n" << row;
    EXPECT_EQ(n, 5);
}

TEST(FiducialWire, ReadingsRoundTripToTheCppProxies) {
    WorldDef w = load_world_text(kWorld + R"(robot_models:
  - name: finder
    devices: [{type: fiducial, fov_deg: 360}, {type: fiducial, max_range_m: 1}]
robots:
  - {name: a, x_m: 2, y_m: 2, model: finder}
  - {name: b, x_m: 4, y_m: 2, heading_deg: 90, fiducial_id: 40}
beacons: [{id: 7, x_m: 2, y_m: 5}]
)", "wire.yaml");
    Simulation sim(w, 1);
    troupe_lcm::robot_data_t msg{};
    msg.header = {1, 0, "a"};
    encode_readings(sim.readings(0), msg);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
    ASSERT_GT(msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
    troupe_lcm::robot_data_t back{};
    ASSERT_GT(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
    ASSERT_EQ(back.fiducials_count, 2);

    const client::Readings r = client::readings_from(back);
    ASSERT_EQ(r.fiducials.size(), 2u);
    EXPECT_FLOAT_EQ(static_cast<float>(r.fiducials[0].fov_rad), static_cast<float>(2 * kPi));
    EXPECT_FLOAT_EQ(static_cast<float>(r.fiducials[1].max_range_m), 1.0f);
    EXPECT_TRUE(r.fiducials[1].items.empty());
    const auto& items = r.fiducials[0].items;
    ASSERT_EQ(items.size(), 2u);
    EXPECT_EQ(items[0].id, 40);  // robot b, 2 m ahead, facing 90 deg to a's left
    EXPECT_TRUE(items[0].robot);
    EXPECT_NEAR(items[0].range_m, 2.0, 1e-6);
    EXPECT_NEAR(items[0].bearing_rad, 0.0, 1e-6);
    EXPECT_NEAR(items[0].orientation_rad, kPi / 2, 1e-6);
    EXPECT_EQ(items[1].id, 7);  // the beacon, 3 m to a's left
    EXPECT_FALSE(items[1].robot);
    EXPECT_NEAR(items[1].range_m, 3.0, 1e-6);
    EXPECT_NEAR(items[1].bearing_rad, kPi / 2, 1e-6);

    // A default-model robot reads no fiducial finders.
    troupe_lcm::robot_data_t plain{};
    encode_readings(sim.readings(1), plain);
    EXPECT_EQ(plain.fiducials_count, 0);
    EXPECT_TRUE(client::readings_from(plain).fiducials.empty());
}

TEST(FiducialWire, GeometryCarriesTheBeaconsAndTheFindersCone) {
    const WorldDef w = load_world_text(kWorld + kFinderModel + "beacons: [{id: 7, x_m: 5.5, y_m: 1}, {id: 3, x_m: 1, y_m: 2.25}]\n",
                                       "geometry.yaml");
    troupe_lcm::world_geometry_t g{};
    encode_geometry(w, g);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(g.getEncodedSize()));
    ASSERT_GT(g.encode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
    troupe_lcm::world_geometry_t back{};
    ASSERT_GT(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
    ASSERT_EQ(back.beacons_count, 2);
    EXPECT_EQ(back.beacon_ids, (std::vector<std::int32_t>{7, 3}));
    EXPECT_EQ(back.beacon_x_m, (std::vector<float>{5.5f, 1.0f}));
    EXPECT_EQ(back.beacon_y_m, (std::vector<float>{1.0f, 2.25f}));
    ASSERT_EQ(back.models_count, 2);
    ASSERT_EQ(back.models[1].devices_count, 1);
    const auto& d = back.models[1].devices[0];
    EXPECT_EQ(d.type, "fiducial");
    EXPECT_FLOAT_EQ(d.cone_min_range_m[0], 0.5f);
    EXPECT_FLOAT_EQ(d.cone_max_range_m[0], 4.0f);
    EXPECT_FLOAT_EQ(d.cone_fov_rad[0], static_cast<float>(deg_to_rad(120)));
    EXPECT_FLOAT_EQ(d.cone_x_m[0], 0.1f);
}
