// The LCM adapter: readings survive encode -> wire bytes -> decode.
#include "lcm_codec.hpp"
#include "simulation.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <troupe_lcm/commands_bundle_t.hpp>
#include <troupe_lcm/readings_bundle_t.hpp>

#include <cstring>
#include <vector>

using namespace troupe;

TEST(LcmCodec, ReadingsRoundTripThroughTheWireFormat) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    test::add_puck(w, 6, 5, Colour::Blue);
    Simulation sim(w, 1);
    troupe_lcm::robot_data_t msg{};
    msg.header = {77, 0, "r0"};
    encode_readings(sim.readings(0), msg);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
    ASSERT_GT(msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
    troupe_lcm::robot_data_t back{};
    ASSERT_GT(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
    EXPECT_EQ(back.header.robot, "r0");
    EXPECT_EQ(back.laser.count, 181);
    EXPECT_FLOAT_EQ(back.laser.ranges_m[90], sim.readings(0).laser.ranges_m[90]);
    ASSERT_EQ(back.blobfinder.blobs_count, 1);
    EXPECT_EQ(back.blobfinder.blobs[0].color, 0x0000FF);
    EXPECT_DOUBLE_EQ(back.gps.x_m, 5.0);
    EXPECT_EQ(back.gripper.paddles, troupe_lcm::gripper_data_t::PADDLES_OPEN);
}

TEST(LcmCodec, GarbageDoesNotDecodeAsACommand) {
    std::vector<std::uint8_t> junk(64, 0xAB);
    troupe_lcm::robot_cmd_t cmd{};
    EXPECT_LT(cmd.decode(junk.data(), 0, static_cast<int>(junk.size())), 0);
}

TEST(LcmCodec, UnknownGripperActionBecomesInvalidAndIsClamped) {
    troupe_lcm::robot_cmd_t cmd{};
    cmd.gripper.action = 42;
    const RobotCommand c = decode_command(cmd);
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    Simulation sim(w, 1);
    EXPECT_TRUE(sim.set_command(0, c));
}

// Found by the fuzzers (tests/fuzz): LCM's generated decoders, hardened at
// build time by proto_lcm/harden_decoders.py, refuse these instead of
// allocating what they claim or overflowing.
TEST(GeneratedDecoders, AnArrayCountLargerThanTheMessageIsRefusedWithoutAllocatingIt) {
    troupe_lcm::robot_data_t msg{};
    msg.laser.count = 3;
    msg.laser.ranges_m = {1.0f, 2.0f, 3.0f};
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
    ASSERT_GT(msg.encode(buf.data(), 0, static_cast<int>(buf.size())), 0);
    // Claim 2^30 ranges: where the count sits, rewrite it (big-endian int32, after the laser's four floats).
    troupe_lcm::robot_data_t probe{};
    const int before_laser = 8 + msg.header._getEncodedSizeNoHash() + 8 + msg.position2d._getEncodedSizeNoHash();
    const std::size_t count_at = static_cast<std::size_t>(before_laser + 4 * 4);
    ASSERT_EQ(buf[count_at + 3], 3);
    buf[count_at] = 0x40;
    buf[count_at + 3] = 0;
    EXPECT_LT(probe.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
    EXPECT_LT(probe.laser.ranges_m.capacity(), 1000u) << "refused before sizing the array";
    buf[count_at] = 0x80;  // and a negative one
    EXPECT_LT(probe.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
}

TEST(GeneratedDecoders, AStringLengthOfIntMinIsRefused) {
    troupe_lcm::robot_cmd_t cmd{};
    cmd.header = {1, 2, "robot0"};
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(cmd.getEncodedSize()));
    ASSERT_GT(cmd.encode(buf.data(), 0, static_cast<int>(buf.size())), 0);
    const std::size_t len_at = 8 + 8 + 8;  // fingerprint, trial_id, step
    ASSERT_EQ(buf[len_at + 3], 7);        // "robot0" and its NUL
    buf[len_at] = 0x80;
    buf[len_at + 1] = buf[len_at + 2] = buf[len_at + 3] = 0;
    troupe_lcm::robot_cmd_t back{};
    EXPECT_LT(back.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
    buf[len_at + 3] = 0;  // zero: not even the NUL
    buf[len_at] = 0;
    EXPECT_LT(back.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
}

namespace {

// A bundle of `bytes` bytes that claims `count` elements: its fingerprint and fields
// before the count as an empty bundle encodes them, then the count, then zeros.
template <class Bundle>
std::vector<std::uint8_t> bundle_claiming(std::int32_t count, std::size_t bytes) {
    Bundle empty{};
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(empty.getEncodedSize()));
    EXPECT_GT(empty.encode(buf.data(), 0, static_cast<int>(buf.size())), 0);
    buf.resize(bytes, 0);
    const std::size_t count_at = static_cast<std::size_t>(empty.getEncodedSize()) - 4;  // the count is the last field before the array
    const auto u = static_cast<std::uint32_t>(count);
    const std::uint8_t be[4] = {std::uint8_t(u >> 24), std::uint8_t(u >> 16), std::uint8_t(u >> 8), std::uint8_t(u)};
    std::memcpy(buf.data() + count_at, be, 4);
    return buf;
}

// Decodes a garbled bundle and gives the bytes its array was sized to (it is refused either way).
template <class Bundle, class Array>
std::size_t claimed_bytes(const std::vector<std::uint8_t>& buf, Array Bundle::*array) {
    Bundle probe{};
    EXPECT_LT(probe.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
    return (probe.*array).capacity() * sizeof(typename Array::value_type);
}

}  // namespace

// A bundle's elements are whole robots' readings or commands, 156 and 45 bytes at
// the least on the wire but 328 and 136 in memory: a count bounded by the bytes
// alone let one 60 kB datagram size 20 MB of readings (and a robot process keeps
// its bundle's capacity). Bounded by each element's fewest bytes, a garbled bundle
// sizes no more than a few times what it is.
TEST(GeneratedDecoders, ABundleCountingMoreRobotsThanItsBytesCanHoldIsRefusedBeforeItIsSized) {
    const std::size_t datagram = 60000;
    const auto all = static_cast<std::int32_t>(datagram - 64);  // a count of as many elements as bytes after it
    const int fewest_readings = troupe_lcm::robot_data_t{}._getEncodedSizeNoHash();
    const int fewest_command = troupe_lcm::robot_cmd_t{}._getEncodedSizeNoHash();
    for (const std::int32_t count : {all, static_cast<std::int32_t>(datagram / static_cast<std::size_t>(fewest_readings))}) {
        SCOPED_TRACE(count);
        EXPECT_LE(claimed_bytes(bundle_claiming<troupe_lcm::readings_bundle_t>(count, datagram), &troupe_lcm::readings_bundle_t::robots), 3 * datagram);
    }
    EXPECT_EQ(claimed_bytes(bundle_claiming<troupe_lcm::readings_bundle_t>(all, datagram), &troupe_lcm::readings_bundle_t::robots), 0u)
        << "refused before sizing the array";
    for (const std::int32_t count : {all, static_cast<std::int32_t>(datagram / static_cast<std::size_t>(fewest_command))}) {
        SCOPED_TRACE(count);
        EXPECT_LE(claimed_bytes(bundle_claiming<troupe_lcm::commands_bundle_t>(count, datagram), &troupe_lcm::commands_bundle_t::commands), 4 * datagram);
    }
}

TEST(GeneratedDecoders, ABundleOfRealReadingsStillDecodes) {
    WorldDef w = test::bare_world();
    for (int k = 0; k < 3; ++k) test::add_robot(w, "r" + std::to_string(k), 2.0 + k, 5, 0);
    Simulation sim(w, 1);
    troupe_lcm::readings_bundle_t bundle{};
    bundle.trial_id = 77;
    bundle.robots_count = 3;
    bundle.robots.resize(3);
    for (int k = 0; k < 3; ++k) {
        bundle.robots[static_cast<std::size_t>(k)].header = {77, 0, "r" + std::to_string(k)};
        encode_readings(sim.readings(k), bundle.robots[static_cast<std::size_t>(k)]);
    }
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(bundle.getEncodedSize()));
    ASSERT_GT(bundle.encode(buf.data(), 0, static_cast<int>(buf.size())), 0);
    troupe_lcm::readings_bundle_t back{};
    ASSERT_EQ(back.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
    ASSERT_EQ(back.robots.size(), 3u);
    EXPECT_EQ(back.robots[2].header.robot, "r2");
    EXPECT_EQ(back.robots[2].laser.count, 181);
}
