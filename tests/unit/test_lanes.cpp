// Lanes (common/lcm_lanes.hpp), the channels' names (common/channels.hpp), the lane receiver's datagram handling
// (proto_lcm/lane_receiver.hpp) and the server's robot table (server/io/robot_links.hpp).
#include "channel_prefix.hpp"
#include "channels.hpp"
#include "lane_receiver.hpp"
#include "lcm_lanes.hpp"
#include "robot_links.hpp"

#include <troupe_lcm/robot_cmd_t.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <regex>
#include <string>
#include <vector>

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

TEST(Lanes, AListeningUrlIsOpenedWithTheLanesReceiveBufferUnlessTheUserChoseOne) {
    EXPECT_EQ(troupe::url_to_listen_on("udpm://239.255.76.67:7450?ttl=0"), "udpm://239.255.76.67:7450?ttl=0&recv_buf_size=4194304");
    EXPECT_EQ(troupe::url_to_listen_on("udpm://239.255.76.67:7450"), "udpm://239.255.76.67:7450?recv_buf_size=4194304");
    EXPECT_EQ(troupe::url_to_listen_on("udpm://239.255.76.67:7450?recv_buf_size=1000"), "udpm://239.255.76.67:7450?recv_buf_size=1000");
    EXPECT_EQ(troupe::url_to_listen_on("memq://"), "memq://") << "only udpm has a kernel buffer to size";
    ::unsetenv("LCM_DEFAULT_URL");
    EXPECT_EQ(troupe::url_to_listen_on(""), "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304") << "LCM's default URL";
}

TEST(ChannelPrefix, IsAPlainNameOrRefusedSayingWhy) {
    EXPECT_EQ(troupe::channel_prefix_error("TROUPE"), "");
    EXPECT_EQ(troupe::channel_prefix_error("trial_7-b"), "");
    EXPECT_NE(troupe::channel_prefix_error(""), "");
    EXPECT_NE(troupe::channel_prefix_error("A(").find("'A('"), std::string::npos);
    EXPECT_NE(troupe::channel_prefix_error("A.*"), "") << "a pattern, not a name";
    EXPECT_NE(troupe::channel_prefix_error("A/B"), "");
    EXPECT_EQ(troupe::channel_prefix_error(std::string(32, 'P')), "");
    EXPECT_NE(troupe::channel_prefix_error(std::string(33, 'P')).find("longer than 32"), std::string::npos);
}

TEST(Channels, AreTheProtocolsNamesUnderThePrefix) {
    const troupe::Channels c("P");
    EXPECT_EQ(c.attach(), "P/ATTACH");
    EXPECT_EQ(c.attach_bundled(), "P/ATTACH_BUNDLED");
    EXPECT_EQ(c.attach_commands_on_lane(), "P/ATTACH_CMD_ON_LANE");
    EXPECT_EQ(c.attach_reply(), "P/ATTACH_REPLY");
    EXPECT_EQ(c.detach(), "P/DETACH");
    EXPECT_EQ(c.data_bundle(), "P/DATA_BUNDLE");
    EXPECT_EQ(c.command_bundle(), "P/CMD_BUNDLE");
    EXPECT_EQ(c.status(), "P/STATUS");
    EXPECT_EQ(c.geometry(), "P/GEOMETRY");
    EXPECT_EQ(c.world(), "P/WORLD");
    EXPECT_EQ(c.event(), "P/EVENT");
    EXPECT_EQ(c.supervisor(), "P/SUPERVISOR");
    EXPECT_EQ(c.data("r0"), "P/r0/DATA");
    EXPECT_EQ(c.command("r0"), "P/r0/CMD");
    EXPECT_EQ(c.state("r0"), "P/r0/STATE");
    EXPECT_EQ(troupe::Channels().status(), "TROUPE/STATUS") << "the default prefix";
}

TEST(Channels, ARobotsLongestChannelIsTheOneItsNamesLengthIsCheckedAgainst) {
    const std::string name(troupe::max_robot_name_chars(6), 'r');
    const troupe::Channels c("TROUPE");
    EXPECT_EQ(c.state(name).size(), troupe::longest_robot_channel_chars("TROUPE", name));
    EXPECT_EQ(c.state(name).size(), troupe::kMaxLcmChannelChars);
    EXPECT_LE(c.data(name).size(), c.state(name).size());
    EXPECT_LE(c.command(name).size(), c.state(name).size());
    EXPECT_EQ(troupe::robot_name_error("TROUPE", name), "");
    EXPECT_NE(troupe::robot_name_error("TROUPE", name + "r"), "");
}

TEST(Channels, NameTheRobotOfARobotsChannelAndNoOther) {
    const troupe::Channels c("P");
    EXPECT_EQ(c.robot_of_data("P/r0/DATA"), "r0");
    EXPECT_EQ(c.robot_of_state("P/robot_7/STATE"), "robot_7");
    EXPECT_EQ(c.robot_of_command("P/a-b/CMD"), "a-b");
    EXPECT_FALSE(c.robot_of_data("P/r0/STATE"));
    EXPECT_FALSE(c.robot_of_data("Q/r0/DATA")) << "another prefix";
    EXPECT_FALSE(c.robot_of_data("PP/r0/DATA"));
    EXPECT_FALSE(c.robot_of_data("P//DATA")) << "no name";
    EXPECT_FALSE(c.robot_of_data("P/a/b/DATA")) << "a name holds no '/'";
    EXPECT_FALSE(c.robot_of_data("P/r0DATA"));
    EXPECT_FALSE(c.robot_of_data("P/DATA"));
    EXPECT_FALSE(c.robot_of_data("P/DATA_BUNDLE"));
    EXPECT_FALSE(c.robot_of_data(""));
}

TEST(Channels, ThePatternsOfEveryRobotMatchEachRobotsChannelAndNothingElse) {
    const troupe::Channels c("P");
    const std::regex command(c.every_robots_command(), std::regex::extended), state(c.every_robots_state(), std::regex::extended),
        both(c.every_robots_data_and_state(), std::regex::extended);
    EXPECT_TRUE(std::regex_match(c.command("r0"), command));
    EXPECT_FALSE(std::regex_match(c.command_bundle(), command));
    EXPECT_FALSE(std::regex_match("Q/r0/CMD", command));
    EXPECT_FALSE(std::regex_match("P/a/b/CMD", command));
    EXPECT_TRUE(std::regex_match(c.state("r0"), state));
    EXPECT_FALSE(std::regex_match(c.data("r0"), state));
    EXPECT_TRUE(std::regex_match(c.data("r0"), both));
    EXPECT_TRUE(std::regex_match(c.state("r0"), both));
    EXPECT_FALSE(std::regex_match(c.command("r0"), both));
    EXPECT_FALSE(std::regex_match(c.data_bundle(), both));
}

TEST(Lanes, OnlyTheTrialsOwnDataLanesAreRecognised) {
    const std::string base = "udpm://239.255.76.67:7450?ttl=0";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7453?ttl=0"), 0);
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7461?ttl=0"), 8);
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7451?ttl=0"), -1) << "the command lane";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7452?ttl=0"), -1) << "the state lane";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7450?ttl=0"), -1) << "the base";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.68:7453?ttl=0"), -1) << "another group";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:9000?ttl=0"), -1) << "past the last lane";
    EXPECT_EQ(troupe::data_lane_of(base, "file:///etc/passwd"), -1);
}

// A lane is its group and port; ttl and recv_buf_size are each socket's own and may differ, in any order.
TEST(Lanes, ALaneIsMatchedByGroupAndPortWithTheOptionsThatDoNotNameItAsASet) {
    const std::string base = "udpm://239.255.76.67:7450?ttl=0";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7453"), 0) << "ttl=0 left out";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7453?ttl=1"), 0) << "another ttl";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7454?ttl=0&recv_buf_size=4194304"), 1) << "a receive buffer added";
    EXPECT_EQ(troupe::data_lane_of(base, "udpm://239.255.76.67:7454?recv_buf_size=4194304&ttl=0"), 1) << "the options in another order";
    EXPECT_EQ(troupe::data_lane_of("udpm://239.255.76.67:7450", "udpm://239.255.76.67:7455?ttl=0"), 2) << "a base without options";

    const troupe::DataLaneMatch other = troupe::match_data_lane(base, "udpm://239.255.76.67:7453?ttl=0&reuse=1");
    EXPECT_EQ(other.lane, -1) << "an option the server cannot weigh";
    EXPECT_NE(other.why.find("'reuse=1'"), std::string::npos) << other.why;
    const troupe::DataLaneMatch group = troupe::match_data_lane(base, "udpm://239.255.76.68:7453?ttl=0");
    EXPECT_NE(group.why.find("group 239.255.76.68"), std::string::npos) << group.why;
    EXPECT_NE(group.why.find(":7453 to :7708"), std::string::npos) << "names the trial's lanes: " << group.why;
    const troupe::DataLaneMatch port = troupe::match_data_lane(base, "udpm://239.255.76.67:7451?ttl=0");
    EXPECT_NE(port.why.find("port 7451"), std::string::npos) << port.why;
    EXPECT_NE(troupe::match_data_lane(base, "tcpq://127.0.0.1:7700").why.find("not a udpm"), std::string::npos);
    EXPECT_NE(troupe::match_data_lane("memq://", "udpm://239.255.76.67:7453").why.find("no data lanes"), std::string::npos);
    EXPECT_EQ(troupe::match_data_lane(base, "udpm://239.255.76.67:7453?ttl=0").why, "");
}

TEST(Lanes, AReceiveBufferIsAddedOnce) {
    EXPECT_EQ(troupe::with_receive_buffer("udpm://239.255.76.67:7451?ttl=0", 1024), "udpm://239.255.76.67:7451?ttl=0&recv_buf_size=1024");
    EXPECT_EQ(troupe::with_receive_buffer("udpm://239.255.76.67:7451", 1024), "udpm://239.255.76.67:7451?recv_buf_size=1024");
    EXPECT_EQ(troupe::with_receive_buffer("udpm://239.255.76.67:7451?recv_buf_size=9", 1024), "udpm://239.255.76.67:7451?recv_buf_size=9");
}

TEST(RobotLinks, FindsRobotsByNameAndByCommandChannel) {
    RobotLinks links(troupe::Channels("P"));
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
    RobotLinks links(troupe::Channels("P"));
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

TEST(RobotLinks, WithEndedNoncesKeptAnAttachmentThatEndedOrWasReplacedIsRememberedAndTheCurrentOneIsNot) {
    RobotLinks links(troupe::Channels("P"), true);  // a trial with a secret
    links.add("robot0");
    links.add("robot1");
    const auto now = RobotLinks::Clock::now();
    EXPECT_TRUE(links.attach(0, 11, -1, now));
    EXPECT_FALSE(links.attach(0, 11, -1, now));
    EXPECT_FALSE(links.has_ended(0, 11)) << "the attachment in progress";
    EXPECT_TRUE(links.attach(0, 22, -1, now)) << "another process takes the robot over";
    EXPECT_TRUE(links.has_ended(0, 11));
    links.detach(0);
    EXPECT_TRUE(links.has_ended(0, 22)) << "a detached attachment has ended too";
    EXPECT_FALSE(links.has_ended(1, 22)) << "nonces are each robot's own";
}

TEST(RobotLinks, WithoutEndedNoncesKeptTheSameNonceAttachesAgainAfterADetach) {
    RobotLinks links(troupe::Channels("P"));
    links.add("robot0");
    const auto now = RobotLinks::Clock::now();
    EXPECT_TRUE(links.attach(0, 7, -1, now));
    links.detach(0);
    EXPECT_FALSE(links.has_ended(0, 7));
    EXPECT_TRUE(links.attach(0, 7, -1, now)) << "a new attachment";
    EXPECT_EQ(links.attached_count(), 1);
}

namespace {

// An LCM short message as it travels: "LC02", a sequence number, the channel, NUL, the payload.
std::vector<std::uint8_t> lcm_datagram(const std::string& channel, const std::vector<std::uint8_t>& payload,
                                       std::uint32_t magic = 0x4c433032) {
    std::vector<std::uint8_t> d(8 + channel.size() + 1 + payload.size(), 0);
    for (int k = 0; k < 4; ++k) d[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(magic >> (24 - 8 * k));
    d[7] = 7;  // the sequence number
    std::size_t at = 8;
    for (char c : channel) d[at++] = static_cast<std::uint8_t>(c);
    ++at;  // the channel's NUL
    for (std::uint8_t b : payload) d[at++] = b;
    return d;
}

}  // namespace

TEST(LaneReceiver, TakesAnLcmShortMessageApartIntoChannelAndPayload) {
    const auto d = lcm_datagram("TROUPE/robot0/CMD", {1, 2, 3});
    const troupe::LcmDatagram m = troupe::parse_lcm_datagram(d.data(), d.size());
    ASSERT_EQ(m.kind, troupe::LcmDatagram::Kind::Message);
    EXPECT_EQ(m.channel, "TROUPE/robot0/CMD");
    ASSERT_EQ(m.payload_size, 3u);
    EXPECT_EQ(m.payload[0], 1);
    EXPECT_EQ(m.payload[2], 3);
    const auto empty = lcm_datagram("C", {});
    EXPECT_EQ(troupe::parse_lcm_datagram(empty.data(), empty.size()).payload_size, 0u) << "an empty payload is a message";
}

TEST(LaneReceiver, RefusesWhatIsNotAWholeLcmMessage) {
    using Kind = troupe::LcmDatagram::Kind;
    const auto kind = [](const std::vector<std::uint8_t>& d) { return troupe::parse_lcm_datagram(d.data(), d.size()).kind; };
    EXPECT_EQ(kind({}), Kind::NotLcm);
    EXPECT_EQ(kind({0x4c, 0x43, 0x30, 0x32, 0, 0, 0}), Kind::NotLcm) << "shorter than the header";
    EXPECT_EQ(kind(lcm_datagram("C", {1}, 0x12345678)), Kind::NotLcm) << "a foreign magic";
    EXPECT_EQ(kind(lcm_datagram("C", {1}, 0x4c433033)), Kind::Fragment) << "LC03: a fragment of a large message";
    EXPECT_EQ(kind(lcm_datagram("", {1})), Kind::NotLcm) << "no channel";
    EXPECT_EQ(kind(lcm_datagram(std::string(63, 'c'), {1})), Kind::Message) << "LCM's longest channel";
    EXPECT_EQ(kind(lcm_datagram(std::string(64, 'c'), {1})), Kind::NotLcm) << "a channel longer than LCM allows";
    auto unterminated = lcm_datagram("TROUPE/robot0/CMD", {});
    unterminated.pop_back();
    EXPECT_EQ(kind(unterminated), Kind::NotLcm) << "the channel never ends";
}

TEST(LaneReceiver, HandsEachMessageToTheSubscriptionsItsWholeChannelMatchesAndCountsTheRest) {
    troupe::LaneReceiver lane("memq://");  // no socket: datagrams are handed in by hand
    EXPECT_FALSE(lane.good());
    EXPECT_NE(lane.error().find("memq://"), std::string::npos) << lane.error();
    std::vector<std::string> commands, everything;
    lane.subscribe("TROUPE/[^/]+/CMD", [&](const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
        troupe_lcm::robot_cmd_t cmd{};
        ASSERT_GE(cmd.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)), 0);
        EXPECT_EQ(rbuf->recv_utime, 1234);
        commands.push_back(channel + "@" + std::to_string(cmd.header.step));
    });
    lane.subscribe(".*", [&](const lcm::ReceiveBuffer*, const std::string& channel) { everything.push_back(channel); });

    troupe_lcm::robot_cmd_t cmd{};
    cmd.header.step = 42;
    std::vector<std::uint8_t> payload(static_cast<std::size_t>(cmd.getEncodedSize()));
    cmd.encode(payload.data(), 0, static_cast<int>(payload.size()));
    const auto ok = lcm_datagram("TROUPE/robot3/CMD", payload);
    EXPECT_TRUE(lane.dispatch(ok.data(), ok.size(), 1234));
    const auto other = lcm_datagram("TROUPE/robot3/CMDX", payload);  // matched whole, not by prefix
    EXPECT_TRUE(lane.dispatch(other.data(), other.size(), 1234));
    const auto garbage = lcm_datagram("TROUPE/robot3/CMD", payload, 0xdeadbeef);
    EXPECT_FALSE(lane.dispatch(garbage.data(), garbage.size(), 1234));
    const auto fragment = lcm_datagram("TROUPE/robot3/CMD", payload, 0x4c433033);
    EXPECT_FALSE(lane.dispatch(fragment.data(), fragment.size(), 1234));
    EXPECT_EQ(commands, std::vector<std::string>{"TROUPE/robot3/CMD@42"});
    EXPECT_EQ(everything, (std::vector<std::string>{"TROUPE/robot3/CMD", "TROUPE/robot3/CMDX"}));
    EXPECT_EQ(lane.counters().not_lcm, 1);
    EXPECT_EQ(lane.counters().fragments, 1);

    troupe::LaneReceiver deaf("memq://");
    deaf.subscribe("TROUPE/robot0/DATA", [](const lcm::ReceiveBuffer*, const std::string&) { FAIL() << "not its channel"; });
    EXPECT_FALSE(deaf.dispatch(ok.data(), ok.size(), 0));
    EXPECT_EQ(deaf.counters().unheard, 1);
}

TEST(LaneReceiver, AnUrlWithoutAMulticastGroupIsRefusedNamingIt) {
    for (const std::string url : {"udpm://10.0.0.1:7450?ttl=0", "udpm://not-an-address:7450", "tcpq://localhost:7700"}) {
        troupe::LaneReceiver lane(url);
        EXPECT_FALSE(lane.good()) << url;
        EXPECT_NE(lane.error().find(url), std::string::npos) << lane.error();
        EXPECT_EQ(lane.handle(), -1);
    }
}
