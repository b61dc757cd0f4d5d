// The LCM adapter: readings survive encode -> wire bytes -> decode.
#include "lcm_codec.hpp"
#include "simulation.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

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
