// Lanes (common/lcm_lanes.hpp) and the server's robot table (server/io/robot_links.hpp).
#include "lcm_lanes.hpp"
#include "robot_links.hpp"

#include <gtest/gtest.h>

using troupe::RobotLinks;

TEST(Lanes, AreDerivedFromTheBaseUrlByPortWithTheSameGroupAndOptions) {
    const std::string base = "udpm://239.255.76.67:7450?ttl=1";
    EXPECT_EQ(troupe::command_lane_url(base), "udpm://239.255.76.67:7451?ttl=1");
    EXPECT_EQ(troupe::state_lane_url(base), "udpm://239.255.76.67:7452?ttl=1");
    EXPECT_EQ(troupe::data_lane_url(base, 0), "udpm://239.255.76.67:7453?ttl=1");
    EXPECT_EQ(troupe::data_lane_url(base, 255), "udpm://239.255.76.67:7708?ttl=1");
    EXPECT_EQ(troupe::data_lane_url(base, 256), "") << "past the last lane";
    EXPECT_EQ(troupe::data_lane_url(base, -1), "");
    EXPECT_EQ(troupe::data_lane_url("udpm://239.255.76.67:7450", 3), "udpm://239.255.76.67:7456");
}

TEST(Lanes, NeedAUdpmBaseUrlAndRoomForTheirPorts) {
    EXPECT_EQ(troupe::command_lane_url("memq://"), "");
    EXPECT_EQ(troupe::command_lane_url("tcpq://localhost:7700"), "");
    EXPECT_EQ(troupe::data_lane_url("udpm://239.255.76.67:65535?ttl=0", 0), "");
    EXPECT_FALSE(troupe::parse_udpm_url("udpm://239.255.76.67"));
    EXPECT_FALSE(troupe::parse_udpm_url("udpm://239.255.76.67:12ab"));
    EXPECT_FALSE(troupe::parse_udpm_url("udpm://:7667"));
    EXPECT_FALSE(troupe::parse_udpm_url("udpm://239.255.76.67:99999"));
}

TEST(Lanes, TheDefaultUrlIsLcmsOwn) {
    ::unsetenv("LCM_DEFAULT_URL");
    EXPECT_EQ(troupe::command_lane_url(""), "udpm://239.255.76.67:7668?ttl=0");
}

TEST(Lanes, OnlyTheTrialsOwnDataLanesAreRecognised) {
    const std::string base = "udpm://239.255.76.67:7450?ttl=0";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7453?ttl=0"), 0);
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7461?ttl=0"), 8);
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7451?ttl=0"), -1) << "the command lane";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7452?ttl=0"), -1) << "the state lane";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7450?ttl=0"), -1) << "the base";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.68:7453?ttl=0"), -1) << "another group";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7453?ttl=5"), -1) << "other options";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:9000?ttl=0"), -1) << "past the last lane";
    EXPECT_EQ(troupe::data_lane_of(base, "file:///etc/passwd"), -1);
}

TEST(Lanes, AReceiveBufferIsAddedOnce) {
    EXPECT_EQ(troupe::with_receive_buffer("udpm://239.255.76.67:7451?ttl=0", 1024), "udpm://239.255.76.67:7451?ttl=0&recv_buf_size=1024");
    EXPECT_EQ(troupe::with_receive_buffer("udpm://239.255.76.67:7451", 1024), "udpm://239.255.76.67:7451?recv_buf_size=1024");
    EXPECT_EQ(troupe::with_receive_buffer("udpm://239.255.76.67:7451?recv_buf_size=9", 1024), "udpm://239.255.76.67:7451?recv_buf_size=9");
}

TEST(RobotLinks, FindsRobotsByNameAndByCommandChannel) {
    RobotLinks links("P");
    for (int i = 0; i < 1000; ++i) links.add("robot" + std::to_string(i));
    EXPECT_EQ(links.index_of("robot0"), 0);
    EXPECT_EQ(links.index_of("robot999"), 999);
    EXPECT_EQ(links.index_of("robot1000"), -1);
    EXPECT_EQ(links.index_of_command_channel("P/robot42/CMD"), 42);
    EXPECT_EQ(links.index_of_command_channel("P/robot42/STATE"), -1);
    EXPECT_EQ(links.index_of_command_channel("Q/robot42/CMD"), -1);
    EXPECT_EQ(links[7].data_channel, "P/robot7/DATA");
}

TEST(RobotLinks, TheRoundCountsDownTheAttachedRobotsStillToAnswer) {
    RobotLinks links("P");
    for (int i = 0; i < 4; ++i) links.add("robot" + std::to_string(i));
    const auto now = RobotLinks::Clock::now();
    EXPECT_TRUE(links.attach(0, 11, -1, now));
    EXPECT_TRUE(links.attach(1, 12, 0, now));
    EXPECT_TRUE(links.attach(2, 13, 1, now));
    EXPECT_EQ(links.attached_count(), 3);
    links.begin_round();
    EXPECT_EQ(links.awaiting(), 3);
    links.answer(0, 0, now);
    links.answer(0, 0, now);  // a repeat does not count twice
    EXPECT_EQ(links.awaiting(), 2);
    EXPECT_FALSE(links.attach(1, 12, 0, now)) << "the same nonce is the same attachment";
    EXPECT_EQ(links.awaiting(), 2) << "and still owes its answer";
    EXPECT_TRUE(links.attach(1, 99, 0, now)) << "a restarted process owes nothing for this round";
    EXPECT_EQ(links.awaiting(), 1);
    EXPECT_TRUE(links.attach(3, 14, 2, now)) << "a late attach owes nothing for this round";
    EXPECT_EQ(links.awaiting(), 1);
    links.detach(2);
    EXPECT_EQ(links.awaiting(), 0);
    EXPECT_EQ(links.attached_count(), 3);
    links.detach(2);  // twice is once
    EXPECT_EQ(links.attached_count(), 3);
    links.begin_round();
    EXPECT_EQ(links.awaiting(), 3);
    EXPECT_EQ(links[1].lane, 0);
    EXPECT_EQ(links[3].lane, 2);
}
