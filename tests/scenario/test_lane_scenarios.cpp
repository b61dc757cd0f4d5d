// Lanes over real LCM (docs/PROTOCOL.md, "Lanes"): a robot process on its own
// data lane hears only its robots' readings, the trial is the same trial as
// on one URL, a client without lanes still takes part, and the monitor can
// still see everything. Bundled readings (docs/PROTOCOL.md, "Bundled
// readings"): processes that ask for bundles and processes that do not, in one
// trial, make the trial the in-process engine makes.
#include "lcm_lanes.hpp"
#include "message_auth.hpp"
#include "scenario.hpp"

#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/attach_reply_t.hpp>
#include <troupe_lcm/attach_request_t.hpp>
#include <troupe_lcm/commands_bundle_t.hpp>
#include <troupe_lcm/readings_bundle_t.hpp>

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <thread>

using nlohmann::json;
using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
using troupe::test::env1_with_limit;
using troupe::test::kEnv1;
using namespace std::chrono_literals;

namespace {

std::vector<std::string> server(const Scene& s, const std::string& world, const std::string& results,
                                std::vector<std::string> extra = {}) {
    std::vector<std::string> a{kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path(results), "--seed", "7"};
    if (extra.empty()) extra = {"--start-wait-ms", "5000"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

// One troupe-robot process for the robots named, on data lane `lane` (-1: the base URL);
// a lane of kBundled + K: data lane K, the process asking for bundled readings.
constexpr int kBundled = 1000;
std::vector<std::string> robots(const Scene& s, const std::string& names, int lane) {
    std::vector<std::string> a{kBin + "/troupe-robot", "--robots", names, "--algorithm", "timer", "--lcm-url", s.url(), "--seed", "7"};
    if (lane >= kBundled) a.insert(a.end(), {"--data-lane", std::to_string(lane - kBundled), "--bundle"});
    else if (lane >= 0) a.insert(a.end(), {"--data-lane", std::to_string(lane)});
    return a;
}

// Runs env1 with its four robots in processes given as (names, lane); returns the results.
// `copies`, when given, gets the counters of what was sent again (resent, repeated), which are left out of the results.
json run(const Scene& s, const std::string& world, const std::string& results,
         const std::vector<std::pair<std::string, int>>& processes, std::vector<std::string> server_extra = {},
         json* copies = nullptr) {
    Process srv(server(s, world, results, server_extra), s.log());
    std::vector<std::unique_ptr<Process>> procs;
    for (const auto& [names, lane] : processes) procs.push_back(std::make_unique<Process>(robots(s, names, lane), s.log()));
    EXPECT_EQ(srv.wait_for(120s), 0) << s.log_text();
    for (auto& p : procs) EXPECT_EQ(p->wait_for(5s), 0) << s.log_text();
    json r = s.results(results);
    r.erase("wall_time_s");
    r.erase("stepping_wall_time_s");
    if (copies) *copies = {{"resent", r["counters"]["resent"]}, {"repeated", r["counters"]["repeated"]}};
    r["counters"].erase("resent");  // how often UDP lost (or delayed) a datagram is not part of the trial
    r["counters"].erase("repeated");
    return r;
}

// An LCM instance read on a thread of its own until stopped (or destroyed), for the listeners below.
struct ListeningThread {
    lcm::LCM lcm;
    std::atomic<bool> done{false};
    std::thread thread;
    explicit ListeningThread(const std::string& url) : lcm(url) { EXPECT_TRUE(lcm.good()); }
    ~ListeningThread() { stop(); }
    // Hands every message on channels matching pattern to owner->on, from now until stopped.
    template <class Owner>
    void start(const std::string& pattern, void (Owner::*on)(const lcm::ReceiveBuffer*, const std::string&), Owner* owner) {
        lcm.subscribe(pattern, on, owner)->setQueueCapacity(100000);
        thread = std::thread([this] { while (!done) lcm.handleTimeout(20); });
    }
    void stop() {
        done = true;
        if (thread.joinable()) thread.join();
    }
};

// Counts the channels heard on one URL.
struct Listener {
    std::map<std::string, int> heard;
    ListeningThread reader;  // after what it fills: it stops before that goes
    explicit Listener(const std::string& url) : reader(url) { reader.start(".*", &Listener::on, this); }
    void stop() { reader.stop(); }
    void on(const lcm::ReceiveBuffer*, const std::string& channel) {
        if (channel != "LCM_SELF_TEST") ++heard[channel];  // LCM's own, sent by every instance that opens
    }
};

// Sends datagrams that are not LCM messages to lane ports of a URL's group, from a thread of its own, until stopped.
struct GarbageSender {
    std::atomic<bool> done{false};
    std::atomic<int> sent{0};
    std::thread thread;
    GarbageSender(const std::string& url, std::vector<int> ports) {
        thread = std::thread([this, url, ports] {
            const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
            const unsigned char ttl = 0;
            ::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
            sockaddr_in to{};
            to.sin_family = AF_INET;
            ::inet_pton(AF_INET, troupe::parse_udpm_url(url)->group.c_str(), &to.sin_addr);
            // Too short; a foreign magic; LCM's magic with a channel that never ends; a fragment.
            const std::vector<std::vector<std::uint8_t>> kinds{
                {0x4c, 0x43},
                {0xde, 0xad, 0xbe, 0xef, 0, 0, 0, 1, 'T', 0, 1, 2},
                {0x4c, 0x43, 0x30, 0x32, 0, 0, 0, 1, 'T', 'R', 'O', 'U', 'P', 'E'},
                {0x4c, 0x43, 0x30, 0x33, 0, 0, 0, 1, 0, 0, 0, 9, 0, 0, 0, 0, 0, 0, 0, 2, 'T', 0, 1}};
            for (std::size_t k = 0; !done; ++k) {
                to.sin_port = htons(static_cast<std::uint16_t>(ports[k % ports.size()]));
                const auto& d = kinds[k % kinds.size()];
                if (::sendto(fd, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) > 0) ++sent;
                std::this_thread::sleep_for(500us);
            }
            ::close(fd);
        });
    }
    ~GarbageSender() { stop(); }
    void stop() {
        done = true;
        if (thread.joinable()) thread.join();
    }
};

}  // namespace

TEST(LaneScenario, DatagramsOnTheLanesThatAreNotLcmAreCountedAndLeaveTheTrialAsItWas) {
    Scene s;
    const std::string world = env1_with_limit(s, 100);
    const std::vector<std::pair<std::string, int>> processes{{"robot0", 0}, {"robot1", 1}, {"robot2", 2}, {"robot3", 3}};
    json clean = run(s, world, "clean.json", processes);
    const auto port = [&](const std::string& url) { return troupe::parse_udpm_url(url)->port; };
    GarbageSender garbage(s.url(), {port(troupe::command_lane_url(s.url())), port(troupe::data_lane_url(s.url(), 0)),
                                    port(troupe::data_lane_url(s.url(), 2))});
    json flooded = run(s, world, "flooded.json", processes);
    garbage.stop();
    EXPECT_GT(garbage.sent.load(), 100);
    // The server reads the command lane itself: what it heard there and could not take is garbled.
    EXPECT_GT(flooded["counters"]["garbled"].get<int>(), 0);
    EXPECT_EQ(flooded["counters"]["detaches_deadline"], 0) << "robots on a flooded data lane kept up";
    flooded["counters"].erase("garbled");
    clean["counters"].erase("garbled");
    flooded.erase("rejected_messages");
    clean.erase("rejected_messages");
    EXPECT_EQ(clean.dump(), flooded.dump()) << "the same trial, bit for bit";
}

TEST(LaneScenario, ATrialOnDataLanesIsTheSameTrialAsOnOneUrlBitForBit) {
    Scene s;
    const std::string world = env1_with_limit(s, 200);
    const json one_url = run(s, world, "one.json", {{"robot0", -1}, {"robot1", -1}, {"robot2", -1}, {"robot3", -1}});
    const json lanes = run(s, world, "lanes.json", {{"robot0", 0}, {"robot1", 1}, {"robot2", 2}, {"robot3", 3}});
    // A client that knows nothing of lanes beside processes on lanes, and two robots sharing a lane.
    const json mixed = run(s, world, "mixed.json", {{"robot0", -1}, {"robot1,robot2", 5}, {"robot3", 6}});
    EXPECT_EQ(one_url.dump(), lanes.dump());
    EXPECT_EQ(one_url.dump(), mixed.dump());
    EXPECT_EQ(lanes["counters"]["attaches"], 4);
    EXPECT_GT(lanes["steps"].get<int>(), 1000);
}

TEST(LaneScenario, AProcessOnItsDataLaneHearsOnlyItsOwnRobotsAndTheBaseCarriesNoReadings) {
    Scene s;
    const std::string world = env1_with_limit(s, 100);
    Listener lane0(troupe::data_lane_url(s.url(), 0));
    Listener base(s.url());
    Listener commands(troupe::command_lane_url(s.url()));
    Listener states(troupe::state_lane_url(s.url()));
    // Recording, so that the server hears STATE and the robots send it.
    run(s, world, "r.json", {{"robot0,robot1", 0}, {"robot2,robot3", 1}}, {"--start-wait-ms", "5000", "--record", s.path("t.lcmlog")});
    lane0.stop();
    base.stop();
    commands.stop();
    states.stop();
    std::string lane0_channels;
    for (const auto& [channel, n] : lane0.heard) lane0_channels += channel + " ";
    EXPECT_GT(lane0.heard["TROUPE/robot0/DATA"], 900);
    EXPECT_GT(lane0.heard["TROUPE/robot1/DATA"], 900);
    EXPECT_EQ(lane0.heard.size(), 2u) << "data lane 0 carries robot0's and robot1's readings and nothing else: " << lane0_channels;
    for (const auto& [channel, n] : base.heard) {
        EXPECT_EQ(channel.find("/DATA"), std::string::npos) << channel << " on the base URL";
        EXPECT_EQ(channel.find("/CMD"), std::string::npos) << channel << " on the base URL";
    }
    EXPECT_GT(base.heard["TROUPE/STATUS"], 0);
    EXPECT_GT(base.heard["TROUPE/ATTACH_REPLY"], 0);
    for (int i = 0; i < 4; ++i) {
        EXPECT_GT(commands.heard["TROUPE/robot" + std::to_string(i) + "/CMD"], 900);
        EXPECT_GT(states.heard["TROUPE/robot" + std::to_string(i) + "/STATE"], 900);
    }
    EXPECT_EQ(commands.heard.size(), 4u) << "the command lane carries the commands alone";
    EXPECT_EQ(states.heard.size(), 4u) << "the state lane carries the robots' STATE alone";
}

TEST(LaneScenario, OnLanesRobotsSendNoStateWhenNobodyHearsIt) {
    Scene s;
    const std::string world = env1_with_limit(s, 60);
    Listener states(troupe::state_lane_url(s.url()));
    const json r = run(s, world, "r.json", {{"robot0", 0}, {"robot1", 1}, {"robot2", 2}, {"robot3", 3}});
    states.stop();
    EXPECT_TRUE(states.heard.empty()) << "the server neither records nor mirrors: STATE would be heard by no one in the trial";
    EXPECT_TRUE(r["complete"].get<bool>());
    // On one URL anyone may be watching: STATE goes out as before.
    Listener base(s.url());
    run(s, world, "one.json", {{"robot0", -1}, {"robot1", -1}, {"robot2", -1}, {"robot3", -1}});
    base.stop();
    EXPECT_GT(base.heard["TROUPE/robot0/STATE"], 500);
}

TEST(LaneScenario, WithMonitorLanesTheMonitorUrlSeesEveryRobotsReadingsCommandsAndState) {
    Scene s;
    const std::string world = env1_with_limit(s, 60);
    Listener monitor(s.url(1));
    run(s, world, "r.json", {{"robot0", 0}, {"robot1", 1}, {"robot2", 2}, {"robot3", 3}},
        {"--start-wait-ms", "5000", "--monitor-url", s.url(1), "--monitor-lanes"});
    monitor.stop();
    for (int i = 0; i < 4; ++i)
        for (const char* part : {"DATA", "CMD", "STATE"})
            EXPECT_GT(monitor.heard["TROUPE/robot" + std::to_string(i) + "/" + part], 500) << "robot" << i << " " << part;
    EXPECT_GT(monitor.heard["TROUPE/STATUS"], 0);
}

TEST(LaneScenario, AnAttachAskingForAUrlThatIsNotADataLaneIsServedOnTheBaseAndCounted) {
    Scene s;
    std::string text = Scene::text_of_file(kEnv1);
    text.erase(text.find("pucks:"), text.find("robots:") - text.find("pucks:"));
    const std::string world = s.write_world("w.yaml", text);
    Process srv(server(s, world, "r.json", {"--start-wait-ms", "1500"}), s.log());
    lcm::LCM lcm(s.url());
    ASSERT_TRUE(lcm.good());
    struct Replies {
        std::vector<troupe_lcm::attach_reply_t> got;
        void on(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::attach_reply_t* r) { got.push_back(*r); }
    } replies;
    lcm.subscribe("TROUPE/ATTACH_REPLY", &Replies::on, &replies);
    troupe_lcm::attach_request_t req{};
    req.robot = "robot0";
    req.client_nonce = 4242;
    req.data_url = "udpm://239.255.76.67:9?ttl=0";  // not this trial's: a message must not make the server open sockets
    const auto give_up = std::chrono::steady_clock::now() + 5s;
    while (replies.got.empty() && std::chrono::steady_clock::now() < give_up) {
        lcm.publish("TROUPE/ATTACH", &req);
        lcm.handleTimeout(100);
    }
    ASSERT_FALSE(replies.got.empty()) << s.log_text();
    EXPECT_TRUE(replies.got[0].accepted);
    EXPECT_EQ(replies.got[0].data_url, "") << "served on the base URL";
    EXPECT_EQ(replies.got[0].command_url, "");
    srv.kill(SIGTERM);
    srv.wait_for(10s);
    EXPECT_GE(s.results("r.json")["counters"]["refused_lanes"].get<int>(), 1);
}

// A lane asked for with other socket options (no ttl, a receive buffer, another order) is the lane;
// one that is not a lane is refused with a reason in the reply, the robot attached on the base URL.
TEST(LaneScenario, ALaneIsTakenByGroupAndPortAndARefusedOneIsExplainedInTheReplyAndCounted) {
    Scene s;
    std::string text = Scene::text_of_file(kEnv1);
    text.erase(text.find("pucks:"), text.find("robots:") - text.find("pucks:"));
    const std::string world = s.write_world("w.yaml", text);
    Process srv(server(s, world, "r.json", {"--start-wait-ms", "3000"}), s.log());
    lcm::LCM lcm(s.url());
    ASSERT_TRUE(lcm.good());
    struct Replies {
        std::map<std::int64_t, troupe_lcm::attach_reply_t> by_nonce;
        void on(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::attach_reply_t* r) { by_nonce[r->client_nonce] = *r; }
    } replies;
    lcm.subscribe("TROUPE/ATTACH_REPLY", &Replies::on, &replies);
    const auto port = troupe::parse_udpm_url(s.url())->port;
    const std::string group = "udpm://239.255.76.67:";
    const auto lane_url = [&](int lane, const std::string& options) { return group + std::to_string(port + 3 + lane) + options; };
    struct Ask {
        std::string robot, url;
    };
    const std::vector<Ask> asks{{"robot0", lane_url(0, "")},                                     // ttl=0 left out
                                {"robot1", lane_url(1, "?recv_buf_size=2097152&ttl=0")},         // a buffer, options reordered
                                {"robot2", lane_url(2, "?ttl=0&reuse_addr=1")},                  // an option the server cannot weigh
                                {"robot3", group + std::to_string(port + 1) + "?ttl=0"}};        // the command lane
    const auto attach = [&](std::int64_t nonce, const Ask& a) {
        troupe_lcm::attach_request_t req{};
        req.robot = a.robot;
        req.client_nonce = nonce;
        req.data_url = a.url;
        const auto give_up = std::chrono::steady_clock::now() + 5s;
        while (!replies.by_nonce.count(nonce) && std::chrono::steady_clock::now() < give_up) {
            lcm.publish("TROUPE/ATTACH", &req);
            lcm.handleTimeout(100);
        }
        EXPECT_TRUE(replies.by_nonce.count(nonce)) << a.robot << "\n" << s.log_text();
        return replies.by_nonce[nonce];
    };
    for (std::size_t k = 0; k < asks.size(); ++k) attach(100 + static_cast<std::int64_t>(k), asks[k]);
    ASSERT_EQ(replies.by_nonce.size(), 4u);
    for (int k : {0, 1}) {
        const auto& r = replies.by_nonce[100 + k];
        EXPECT_TRUE(r.accepted);
        EXPECT_EQ(r.reason, "") << asks[k].url;
        EXPECT_EQ(r.data_url, troupe::data_lane_url(s.url(), k)) << "the lane, as the server publishes on it";
        EXPECT_EQ(r.command_url, troupe::command_lane_url(s.url()));
    }
    for (int k : {2, 3}) {
        const auto& r = replies.by_nonce[100 + k];
        EXPECT_TRUE(r.accepted) << "attached on the base URL";
        EXPECT_EQ(r.data_url, "");
        EXPECT_EQ(r.command_url, "");
        EXPECT_NE(r.reason.find("the data lane was refused"), std::string::npos) << r.reason;
    }
    EXPECT_NE(replies.by_nonce[102].reason.find("'reuse_addr=1'"), std::string::npos) << replies.by_nonce[102].reason;
    EXPECT_NE(replies.by_nonce[103].reason.find("port " + std::to_string(port + 1)), std::string::npos) << replies.by_nonce[103].reason;
    // robot0's DATA comes on its lane, heard there with a socket opened without a ttl.
    Listener lane0(lane_url(0, ""));
    const auto until = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < until && lane0.heard["TROUPE/robot0/DATA"] == 0) std::this_thread::sleep_for(20ms);
    lane0.stop();
    EXPECT_GT(lane0.heard["TROUPE/robot0/DATA"], 0);
    srv.kill(SIGTERM);
    srv.wait_for(10s);
    EXPECT_EQ(s.results("r.json")["counters"]["refused_lanes"].get<int>(), 2);
}

// A robot whose LCM joins the group of every URL it publishes on (Java's LCM 1.3.1) hears the whole
// team's commands when it sends on the command lane. Sent on its own data lane instead, its commands
// reach the server there, it hears none but its own, and the trial is the same bit for bit.
TEST(LaneScenario, CommandsSentOnTheRobotsDataLaneMakeTheSameTrialAndSpareItTheTeamsCommands) {
    Scene s;
    const std::string world = env1_with_limit(s, 200);
    // What such a robot's socket on the command lane hears: every robot's CMD.
    Listener joined_command_lane(troupe::command_lane_url(s.url()));
    const json usual = run(s, world, "usual.json", {{"robot0,robot1,robot2", 0}, {"robot3", 1}});
    joined_command_lane.stop();
    // Its socket on its own data lane, when it sends its commands there.
    Listener own_lane(troupe::data_lane_url(s.url(), 1));
    Process srv(server(s, world, "on_lane.json"), s.log());
    Process team(robots(s, "robot0,robot1,robot2", 0), s.log());
    auto lone = robots(s, "robot3", 1);
    lone.push_back("--commands-on-data-lane");
    Process robot3(lone, s.log());
    EXPECT_EQ(srv.wait_for(120s), 0) << s.log_text();
    EXPECT_EQ(team.wait_for(5s), 0);
    EXPECT_EQ(robot3.wait_for(5s), 0);
    own_lane.stop();
    json on_lane = s.results("on_lane.json");
    for (const char* key : {"wall_time_s", "stepping_wall_time_s"}) on_lane.erase(key);
    for (const char* key : {"resent", "repeated"}) on_lane["counters"].erase(key);
    EXPECT_EQ(usual.dump(), on_lane.dump());

    int others_heard = 0;
    for (const auto& [channel, n] : joined_command_lane.heard)
        if (channel != "TROUPE/robot3/CMD") others_heard += n;
    int others_on_lane = 0;
    std::string lane_channels;
    for (const auto& [channel, n] : own_lane.heard) {
        lane_channels += channel + " ";
        if (channel.find("/CMD") != std::string::npos && channel != "TROUPE/robot3/CMD") others_on_lane += n;
    }
    const int steps = usual["steps"].get<int>();
    EXPECT_GE(others_heard, 3 * steps) << "on the command lane it hears the three others' commands every step";
    EXPECT_EQ(others_on_lane, 0) << lane_channels;
    EXPECT_GE(own_lane.heard["TROUPE/robot3/CMD"], steps) << "its commands went out on its lane";
    ::testing::Test::RecordProperty("others_commands_heard_on_the_command_lane", others_heard);
    ::testing::Test::RecordProperty("datagrams_heard_on_its_own_data_lane",
                                    own_lane.heard["TROUPE/robot3/DATA"] + own_lane.heard["TROUPE/robot3/CMD"]);
    std::printf("steps %d: a socket joined to the command lane heard %d commands of other robots; its own data lane carried "
                "%d DATA and %d CMD of robot3 and %d of others\n",
                steps, others_heard, own_lane.heard["TROUPE/robot3/DATA"], own_lane.heard["TROUPE/robot3/CMD"], others_on_lane);
}

TEST(LaneScenario, BundledAndUnbundledClientsInOneTrialMakeTheInProcessTrialBitForBit) {
    Scene s;
    const std::string world = env1_with_limit(s, 200);
    Listener lane0(troupe::data_lane_url(s.url(), 0));
    Listener commands(troupe::command_lane_url(s.url()));
    // Two robots bundled on lane 0, one on lane 1 that asks for no bundle, and one on the base URL
    // that knows nothing of lanes (its attach request as a client before bundles sends it).
    json copies;
    const json mixed = run(s, world, "mixed.json", {{"robot0,robot1", kBundled + 0}, {"robot2", 1}, {"robot3", -1}}, {}, &copies);
    lane0.stop();
    commands.stop();
    const json plain = run(s, world, "plain.json", {{"robot0,robot1", 0}, {"robot2", 1}, {"robot3", -1}});
    EXPECT_EQ(plain.dump(), mixed.dump()) << "bundles change how readings travel, not the trial";
    EXPECT_EQ(mixed["counters"]["attaches"], 4);
    EXPECT_EQ(mixed["counters"]["detaches_deadline"], 0);
    EXPECT_GT(mixed["steps"].get<int>(), 1000);
    // Lane 0 carried bundles, a step's readings of both robots in one each, and no robot's own DATA
    // but those the server sent again when a command was late (resent counts every robot's).
    const int steps = mixed["steps"].get<int>();
    const int resent = copies["resent"].get<int>(), repeated = copies["repeated"].get<int>();
    EXPECT_GE(lane0.heard["TROUPE/DATA_BUNDLE"], steps * 9 / 10);  // the listener may lose a few
    EXPECT_LE(lane0.heard["TROUPE/DATA_BUNDLE"], steps + 5);
    EXPECT_LE(lane0.heard["TROUPE/robot0/DATA"] + lane0.heard["TROUPE/robot1/DATA"], resent);
    // Their commands came back bundled too, one datagram a step; alone only as answers to readings sent
    // again or as a robot's own copy when the next step was late (which the server counts as repeated,
    // the first having arrived on a network that loses nothing); robot2's alone, as ever.
    EXPECT_GE(commands.heard["TROUPE/CMD_BUNDLE"], steps * 9 / 10);
    EXPECT_LE(commands.heard["TROUPE/robot0/CMD"] + commands.heard["TROUPE/robot1/CMD"], resent + repeated);
    EXPECT_GE(commands.heard["TROUPE/robot2/CMD"], steps * 9 / 10);

    // The same trial in process: the same state hash.
    Process in({kBin + "/troupe-run", "--no-plots", "trial", world, "--engine", "inprocess", "--algorithm", "timer", "--seed", "7",
                "--out", s.path("inprocess")},
               s.log());
    ASSERT_EQ(in.wait_for(120s), 0) << s.log_text();
    const json inprocess = s.results("inprocess/results.json");
    EXPECT_EQ(inprocess["state_hash"], mixed["state_hash"]);
    EXPECT_EQ(inprocess["steps"], mixed["steps"]);
    EXPECT_EQ(inprocess["deposits"], mixed["deposits"]);
}

TEST(LaneScenario, BundledReadingsAreRecordedAndMirroredAsEachRobotsOwnData) {
    Scene s;
    const std::string world = env1_with_limit(s, 60);
    Listener monitor(s.url(1));
    run(s, world, "r.json", {{"robot0,robot1,robot2,robot3", kBundled + 0}},
        {"--start-wait-ms", "5000", "--monitor-url", s.url(1), "--monitor-lanes"});
    monitor.stop();
    for (int i = 0; i < 4; ++i)
        EXPECT_GT(monitor.heard["TROUPE/robot" + std::to_string(i) + "/DATA"], 500) << "robot" << i;
    EXPECT_EQ(monitor.heard.count("TROUPE/DATA_BUNDLE"), 0u) << "the monitor sees each robot's readings, as without bundles";
}

TEST(LaneScenario, ABundleAskedForWithoutADataLaneIsAClearError) {
    Scene s;
    Process p({kBin + "/troupe-robot", "--robot", "robot0", "--algorithm", "timer", "--lcm-url", s.url(), "--bundle"}, s.log());
    EXPECT_EQ(p.wait_for(10s), 2);
    EXPECT_NE(s.log_text().find("--bundle needs a data lane"), std::string::npos) << s.log_text();
}

// Every bundle on one lane, decoded, with its datagram's size.
struct BundleListener {
    std::vector<std::pair<troupe_lcm::readings_bundle_t, int>> bundles;
    int garbled = 0;
    ListeningThread reader;  // after what it fills: it stops before that goes
    // A deep receive buffer: the test's own socket must not lose what the robots' process got.
    explicit BundleListener(const std::string& url) : reader(troupe::with_receive_buffer(url, troupe::kLaneReceiveBufferBytes)) {
        reader.start("TROUPE/DATA_BUNDLE", &BundleListener::on, this);
    }
    void stop() { reader.stop(); }
    void on(const lcm::ReceiveBuffer* rbuf, const std::string&) {
        troupe_lcm::readings_bundle_t b{};
        if (b.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) ++garbled;
        else bundles.emplace_back(std::move(b), static_cast<int>(rbuf->data_size));
    }
};

TEST(LaneScenario, ManyRobotsOfOneProcessGetAStepsReadingsInAsFewDatagramsAsFit) {
    Scene s;
    // 128 robots: their readings (about 1 kB each) take more than one datagram.
    const std::string world = s.path("scale128.yaml");
    Process gen({"/usr/bin/python3", std::string(TROUPE_SOURCE_DIR) + "/tools/bench/scale_world.py", "128", world, "--time-limit-s", "5"},
                s.log());
    ASSERT_EQ(gen.wait_for(30s), 0) << s.log_text();
    std::string names;
    for (int i = 0; i < 128; ++i) names += (i ? ",robot" : "robot") + std::to_string(i);
    BundleListener lane0(troupe::data_lane_url(s.url(), 0));
    Process srv(server(s, world, "r.json"), s.log());
    Process robots({kBin + "/troupe-robot", "--robots", names, "--algorithm", "standard", "--lcm-url", s.url(), "--seed", "7",
                    "--data-lane", "0", "--bundle"},
                   s.log());
    ASSERT_EQ(srv.wait_for(120s), 0) << s.log_text();
    EXPECT_EQ(robots.wait_for(10s), 0) << s.log_text();
    lane0.stop();
    const json r = s.results("r.json");
    EXPECT_EQ(r["counters"]["detaches_deadline"], 0);
    EXPECT_EQ(lane0.garbled, 0);
    ASSERT_FALSE(lane0.bundles.empty());
    // Per step: every robot once, each bundle one datagram, and no bundle that the next one's first robot would have fitted in.
    const int limit = 65499 - static_cast<int>(std::string("TROUPE/DATA_BUNDLE").size()) - 1;
    std::map<std::int64_t, std::vector<std::size_t>> of_step;
    for (std::size_t k = 0; k < lane0.bundles.size(); ++k) of_step[lane0.bundles[k].first.step].push_back(k);
    // The listener is a socket of the test's like any other: under a loaded machine it may lose a
    // datagram the robots' process got, so the steps it heard whole are checked, and most must be.
    const int steps = r["steps"].get<int>();
    int whole = 0;
    for (const auto& [step, ks] : of_step) {
        std::set<std::string> robots_seen;
        for (std::size_t j = 0; j < ks.size(); ++j) {
            const auto& [b, size] = lane0.bundles[ks[j]];
            EXPECT_LE(b.getEncodedSize(), limit);
            EXPECT_EQ(b.getEncodedSize(), size);
            for (const auto& d : b.robots) {
                EXPECT_EQ(d.header.step, step);
                EXPECT_TRUE(robots_seen.insert(d.header.robot).second) << d.header.robot << " twice in step " << step;
            }
        }
        if (robots_seen.size() != 128u) continue;
        ++whole;
        for (std::size_t j = 0; j + 1 < ks.size(); ++j)
            EXPECT_GT(lane0.bundles[ks[j]].first.getEncodedSize() + lane0.bundles[ks[j + 1]].first.robots[0]._getEncodedSizeNoHash(), limit)
                << "step " << step << ": bundle " << j << " had room for the next robot";
    }
    EXPECT_GE(whole, steps * 9 / 10) << "steps heard whole: " << whole << " of " << steps;
    // 128 robots' readings are larger than one datagram: more than one bundle a step, few enough.
    std::size_t most = 0;
    for (const auto& [step, ks] : of_step) most = std::max(most, ks.size());
    EXPECT_GE(most, 2u);
    EXPECT_LE(most, 4u);
}

TEST(LaneScenario, WithATrialSecretBundledCommandsAreCheckedOneByOneAndAnUnsignedOneInABundleIsRefused) {
    Scene s;
    const std::string world = env1_with_limit(s, 100);
    troupe::TrialSecret::write_fresh(s.path("secret"));
    const auto signed_by_secret = [&](std::vector<std::string> a) {
        a.insert(a.end(), {"--secret-file", s.path("secret")});
        return a;
    };
    json r;
    int forged = 0;
    {
        Process srv(signed_by_secret(server(s, world, "r.json")), s.log());
        Process first(signed_by_secret(robots(s, "robot0,robot1", kBundled + 0)), s.log());
        Process second(signed_by_secret(robots(s, "robot2,robot3", kBundled + 1)), s.log());
        // Unsigned commands for robot0, bundled, on the command lane all through the trial.
        std::atomic<bool> done{false};
        std::thread forger([&] {
            lcm::LCM lcm(troupe::command_lane_url(s.url()));
            troupe_lcm::commands_bundle_t bundle{};
            bundle.commands_count = 1;
            bundle.commands.resize(1);
            bundle.commands[0].header.robot = "robot0";
            bundle.commands[0].position2d.vx_mps = 0.3;
            while (!done) {
                lcm.publish("TROUPE/CMD_BUNDLE", &bundle);
                ++forged;
                std::this_thread::sleep_for(1ms);
            }
        });
        EXPECT_EQ(srv.wait_for(120s), 0) << s.log_text();
        done = true;
        forger.join();
        EXPECT_EQ(first.wait_for(5s), 0) << s.log_text();
        EXPECT_EQ(second.wait_for(5s), 0) << s.log_text();
        r = s.results("r.json");
    }
    // How many the forger sent depends only on how long the trial took on this machine (it was 88 in one
    // run, in about 0.2 s): a few are enough, and the server must have refused some of them.
    EXPECT_GT(forged, 10);
    EXPECT_GT(r["counters"]["bad_mac"].get<int>(), 0) << "each command of a bundle is checked against the secret";
    EXPECT_EQ(r["counters"]["detaches_deadline"], 0);
    // The signed, bundled trial is the trial without a secret and without bundles.
    const json plain = run(s, world, "plain.json", {{"robot0,robot1", 0}, {"robot2,robot3", 1}});
    EXPECT_EQ(r["state_hash"], plain["state_hash"]);
    EXPECT_EQ(r["steps"], plain["steps"]);
}

TEST(LaneScenario, ARepeatOfABundledAttachWithoutItsLaneLeavesTheServerRunning) {
    // A repeat of an attach request (same robot, same nonce: heard on the wire) that names no
    // data lane moves the robot off its lane; its readings must then go out one by one on the
    // base URL, not into a bundle of lane -1 (which took the server down).
    Scene s;
    const std::string world = env1_with_limit(s, 300);
    Process srv(server(s, world, "r.json", {"--deadline-ms", "3000"}), s.log());
    lcm::LCM lcm(s.url());
    ASSERT_TRUE(lcm.good());
    struct Heard {
        std::vector<troupe_lcm::attach_request_t> got;
        void on(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::attach_request_t* r) { got.push_back(*r); }
    } heard;
    lcm.subscribe("TROUPE/ATTACH_BUNDLED", &Heard::on, &heard);
    Process first(robots(s, "robot0,robot1", kBundled + 0), s.log());
    Process second(robots(s, "robot2,robot3", kBundled + 1), s.log());
    const auto give_up = std::chrono::steady_clock::now() + 10s;
    while (heard.got.empty() && std::chrono::steady_clock::now() < give_up) lcm.handleTimeout(50);
    ASSERT_FALSE(heard.got.empty()) << s.log_text();
    troupe_lcm::attach_request_t repeat = heard.got[0];
    repeat.data_url = "";
    for (int k = 0; k < 20; ++k) {
        lcm.publish("TROUPE/ATTACH", &repeat);
        lcm.publish("TROUPE/ATTACH_BUNDLED", &repeat);
        lcm.handleTimeout(20);
    }
    EXPECT_EQ(srv.wait_for(120s), 0) << s.log_text();
    first.kill(SIGTERM);
    second.kill(SIGTERM);
    first.wait_for(5s);
    second.wait_for(5s);
    const json r = s.results("r.json");
    EXPECT_EQ(r["steps"].get<int>(), 3000) << "the trial ran to its limit (300 s)";
}
