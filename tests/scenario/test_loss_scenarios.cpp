// Lock-step on a network that loses datagrams (docs/PROTOCOL.md, "Lost
// datagrams"): in the test's own network namespace an nftables rule drops
// the trial's UDP datagrams as they arrive, at random or all of them for a
// while in one direction. Each lossy trial must be the loss-free trial bit for
// bit, with no robot detached: the resends of both sides, timed from the
// measured round trips, bring every step through.
#include "lcm_lanes.hpp"
#include "scenario.hpp"
#include "status_watch.hpp"

#include <lcm/lcm-cpp.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

using nlohmann::json;
using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
using troupe::test::env1_with_limit;
using namespace std::chrono_literals;

namespace {

// What a command prints, and whether it succeeded.
bool shell(const std::string& command, std::string* out = nullptr) {
    FILE* p = ::popen((command + " 2>&1").c_str(), "r");
    if (!p) return false;
    std::string text;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) text += buf;
    const int status = ::pclose(p);
    if (out) *out = text;
    return status == 0;
}

// Only inside a network namespace of the test's own (tools/in_netns.sh): a rule on the machine's
// own loopback would drop everyone's datagrams.
bool in_private_namespace() {
    std::string links;
    return shell("ip -o link show", &links) && std::count(links.begin(), links.end(), '\n') == 1;
}

// An nftables table of the test's that drops UDP datagrams to ports [from, to] as they arrive:
// per_mille of them at random (1000: all), counting what it dropped. Removed when destroyed. Its one
// name is safe: each test runs in a network namespace of its own, with tables of its own.
class DropRule {
public:
    DropRule(const Scene& s, int from, int to, int per_mille) : file_(s.path("drop.nft")) {
        std::ofstream(file_) << "table inet troupe_test_loss {\n  counter dropped {}\n  chain in {\n"
                             << "    type filter hook input priority 0;\n    udp dport " << from << "-" << to
                             << (per_mille < 1000 ? " numgen random mod 1000 < " + std::to_string(per_mille) : std::string())
                             << " counter name dropped drop\n  }\n}\n";
        std::string out;
        ok_ = shell("nft -f " + file_, &out);
        EXPECT_TRUE(ok_) << "nft -f " << file_ << ": " << out;
    }
    ~DropRule() { remove(); }
    void remove() {
        if (ok_) shell("nft delete table inet troupe_test_loss");
        ok_ = false;
    }
    long dropped() const {
        std::string out;
        shell("nft list counter inet troupe_test_loss dropped", &out);
        const auto at = out.find("packets ");
        return at == std::string::npos ? -1 : std::atol(out.c_str() + at + 8);
    }

private:
    std::string file_;
    bool ok_ = false;
};

int port_of(const std::string& url) { return troupe::parse_udpm_url(url)->port; }

// env1's four Timer-based robots, each process on a data lane of its own.
struct Trial {
    std::unique_ptr<Process> server;
    std::vector<std::unique_ptr<Process>> robots;
    Trial(const Scene& s, const std::string& world, const std::string& results) {
        server = std::make_unique<Process>(std::vector<std::string>{kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results",
                                                                    s.path(results), "--seed", "7", "--start-wait-ms", "10000"},
                                           s.log());
        for (int i = 0; i < 4; ++i)
            robots.push_back(std::make_unique<Process>(
                std::vector<std::string>{kBin + "/troupe-robot", "--robot", "robot" + std::to_string(i), "--algorithm", "timer",
                                         "--lcm-url", s.url(), "--seed", "7", "--data-lane", std::to_string(i)},
                s.log()));
    }
    json finish(const Scene& s, const std::string& results) {
        EXPECT_EQ(server->wait_for(180s), 0) << s.log_text();
        for (auto& r : robots) EXPECT_EQ(r->wait_for(10s), 0) << s.log_text();
        json j = s.results(results);
        j.erase("wall_time_s");
        j.erase("stepping_wall_time_s");
        return j;
    }
};

// The trial as a user compares it: everything but how often datagrams were sent again (and how many the
// kernel dropped on a full receive buffer, which says how busy the machine was, not what the trial did).
json course_of(json r) {
    r["counters"].erase("resent");
    r["counters"].erase("repeated");
    r["counters"].erase("dropped");
    return r;
}

// Waits until the trial's STATUS says it has passed step, or until timeout.
bool wait_for_step(const Scene& s, std::int64_t step, std::chrono::milliseconds timeout) {
    lcm::LCM lcm(s.url());
    troupe::test::StatusWatch status(lcm);
    return status.wait_for_step(step, timeout);
}

}  // namespace

TEST(LossScenario, AtFivePercentOfDatagramsLostTheTrialIsTheLossFreeTrialBitForBitAndNoRobotLeaves) {
    ASSERT_TRUE(in_private_namespace()) << "needs a network namespace of its own (root and unshare): tools/in_netns.sh";
    Scene s;
    const std::string world = env1_with_limit(s, 150);
    const json clean = Trial(s, world, "clean.json").finish(s, "clean.json");
    // Every port of the trial: its URL, the command and state lanes, the four data lanes.
    DropRule loss(s, port_of(s.url()), port_of(s.url()) + 3 + 3, 50);
    const json lossy = Trial(s, world, "lossy.json").finish(s, "lossy.json");
    const long dropped = loss.dropped();
    loss.remove();
    EXPECT_GT(dropped, 100) << "the rule dropped datagrams";
    EXPECT_EQ(lossy["counters"]["detaches_deadline"], 0) << s.log_text();
    EXPECT_EQ(lossy["robots"][0]["detaches"], 0);
    EXPECT_GT(lossy["counters"]["resent"].get<int>(), 0) << "lost readings were sent again";
    EXPECT_GT(lossy["steps"].get<int>(), 1000);
    EXPECT_EQ(course_of(clean).dump(), course_of(lossy).dump()) << "the same trial, bit for bit";
}

TEST(LossScenario, AThreeHundredMillisecondStallEachWayLeavesTheTrialAsItWasAndNoRobotLeaves) {
    ASSERT_TRUE(in_private_namespace()) << "needs a network namespace of its own (root and unshare): tools/in_netns.sh";
    Scene s;
    const std::string world = env1_with_limit(s, 300);
    const json clean = Trial(s, world, "clean.json").finish(s, "clean.json");
    Trial stalled(s, world, "stalled.json");
    const int base = port_of(s.url());
    // Server to robots: nothing reaches the data lanes for 300 ms.
    ASSERT_TRUE(wait_for_step(s, 300, 60s)) << s.log_text();
    long to_robots = 0, to_server = 0;
    {
        DropRule stall(s, base + 3, base + 3 + 3, 1000);
        std::this_thread::sleep_for(300ms);
        to_robots = stall.dropped();
    }
    // Robots to server: nothing reaches the command lane for 300 ms.
    ASSERT_TRUE(wait_for_step(s, 800, 60s)) << s.log_text();
    {
        DropRule stall(s, base + 1, base + 1, 1000);
        std::this_thread::sleep_for(300ms);
        to_server = stall.dropped();
    }
    const json r = stalled.finish(s, "stalled.json");
    EXPECT_GT(to_robots, 0) << "readings were lost in the first stall";
    EXPECT_GT(to_server, 0) << "commands were lost in the second stall";
    EXPECT_EQ(r["counters"]["detaches_deadline"], 0) << s.log_text();
    for (int i = 0; i < 4; ++i) EXPECT_EQ(r["robots"][i]["detaches"], 0) << i;
    EXPECT_EQ(course_of(clean).dump(), course_of(r).dump()) << "the same trial, bit for bit";
}
