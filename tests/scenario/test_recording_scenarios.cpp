// Re-simulation recordings of trials over LCM (docs/VIEWER.md): troupe-server
// in lock-step keeps the trial's inputs alone (--record FILE.trec), and
// troupe-view replays them by running the named controllers again in its own
// process. As a user checks it: a lock-step trial of four troupe-robot
// processes so recorded exports to the in-process trial's LCM log, event for
// event; a recording whose robots were not the controllers it names is an
// error at the first step they part, never another trial shown as this one;
// and the server refuses, before anything runs, a recording it cannot keep.
#include "scenario.hpp"
#include "status_watch.hpp"

#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/supervisor_cmd_t.hpp>
#include <troupe_lcm/world_snapshot_t.hpp>

#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <thread>
#include <fstream>
#include <sstream>

using troupe::test::kBin;
using troupe::test::Process;
using troupe::test::Scene;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

struct Event {
    std::string channel;
    std::int64_t timestamp;
    std::vector<std::uint8_t> data;
};

std::vector<Event> events_of(const std::string& path) {
    std::vector<Event> out;
    lcm::LogFile log(path, "r");
    EXPECT_TRUE(log.good()) << path;
    while (const lcm::LogEvent* e = log.readNextEvent()) {
        const auto* p = static_cast<const std::uint8_t*>(e->data);
        out.push_back({e->channel, e->timestamp, std::vector<std::uint8_t>(p, p + e->datalen)});
    }
    return out;
}

int run(const Scene& s, std::vector<std::string> args, std::chrono::seconds limit = 120s) {
    Process p(std::move(args), s.log());
    return p.wait_for(limit);
}

}  // namespace

TEST(RecordingScenario, ALockStepTrialRecordedAsItsInputsReplaysAsTheSameTrialInProcess) {
    Scene s;
    const std::string world = troupe::test::env1_with_limit(s, 200);
    ASSERT_EQ(run(s, {kBin + "/troupe-run", "--no-plots", "trial", world, "--engine", "lcm", "--algorithm", "probabilistic", "--seed", "3",
                      "--record", "--record-format", "resim", "--out", s.path("lcm"), "--lcm-url", s.url()}),
              0)
        << s.log_text();
    ASSERT_EQ(run(s, {kBin + "/troupe-run", "--no-plots", "trial", world, "--engine", "inprocess", "--algorithm", "probabilistic", "--seed",
                      "3", "--record", "--out", s.path("inprocess")}),
              0)
        << s.log_text();
    EXPECT_EQ(s.results("lcm/results.json")["state_hash"], s.results("inprocess/results.json")["state_hash"]);
    // A few dozen bytes a step, against the LCM log's five thousand.
    const double steps = s.results("lcm/results.json")["steps"].get<double>();
    EXPECT_LT(static_cast<double>(fs::file_size(s.path("lcm/trial.trec"))) / steps, 60.0);

    ASSERT_EQ(run(s, {kBin + "/troupe-view", "export", s.path("lcm/trial.trec"), "--out", s.path("lcm/exported.lcmlog")}), 0) << s.log_text();
    const std::vector<Event> a = events_of(s.path("lcm/exported.lcmlog")), b = events_of(s.path("inprocess/trial.lcmlog"));
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 8000u);
    std::size_t same = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].channel, b[i].channel) << "event " << i;
        ASSERT_EQ(a[i].timestamp, b[i].timestamp) << "event " << i << " on " << a[i].channel;
        ASSERT_EQ(a[i].data.size(), b[i].data.size()) << "event " << i << " on " << a[i].channel;
        // Every message but for the trial's id (the server's, not the in-process engine's), which
        // follows the fingerprint: the first field of every message's header.
        ASSERT_GE(a[i].data.size(), 16u);
        EXPECT_EQ(std::memcmp(a[i].data.data(), b[i].data.data(), 8), 0) << "event " << i << " on " << a[i].channel;
        if (std::memcmp(a[i].data.data() + 16, b[i].data.data() + 16, a[i].data.size() - 16) == 0) ++same;
        else ADD_FAILURE() << "event " << i << " on " << a[i].channel << " differs";
    }
    EXPECT_EQ(same, a.size());
}

// With one robot stopped (SIGSTOP), the server waits for its answer with the others' commands for
// the step already taken in: an end from the supervisor then comes with commands for a step that is
// never taken, and the replay ends there too, with them.
TEST(RecordingScenario, ATrialEndedBySupervisorMidRoundReplaysToItsEnd) {
    Scene s;
    const std::string world = troupe::test::env1_with_limit(s, 600);
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--seed", "6", "--status-every", "10", "--deadline-ms", "5000",
                    "--record", s.path("t.trec"), "--record-robots", "timer", "--results", s.path("r.json")},
                   s.log());
    std::vector<std::unique_ptr<Process>> robots;
    for (int i = 0; i < 4; ++i)
        robots.push_back(std::make_unique<Process>(std::vector<std::string>{kBin + "/troupe-robot", "--robot", "robot" + std::to_string(i),
                                                                            "--algorithm", "timer", "--seed", "6", "--no-state",
                                                                            "--lcm-url", s.url()},
                                                   s.log()));
    lcm::LCM lcm(s.url());
    ASSERT_TRUE(lcm.good());
    troupe::test::StatusWatch status(lcm);
    ASSERT_TRUE(status.wait_for_step(150, 20s)) << s.log_text();
    robots[3]->kill(SIGSTOP);
    std::this_thread::sleep_for(300ms);  // the round it is in: the other three have answered
    troupe_lcm::supervisor_cmd_t end{};
    end.trial_id = status.trial_id();
    end.action = troupe_lcm::supervisor_cmd_t::END_TRIAL;
    lcm.publish("TROUPE/SUPERVISOR", &end);
    ASSERT_EQ(server.wait_for(30s), 0) << s.log_text();
    robots[3]->kill(SIGCONT);
    for (auto& r : robots) r->wait_for(10s);
    const troupe::test::json r = s.results("r.json");
    EXPECT_EQ(r["end_reason"], "supervisor");
    EXPECT_EQ(r["counters"]["detaches_deadline"], 0);

    ASSERT_EQ(run(s, {kBin + "/troupe-view", "export", s.path("t.trec"), "--out", s.path("t.lcmlog")}), 0) << s.log_text();
    // The replay's last snapshot is the state the server ended in.
    troupe_lcm::world_snapshot_t last{};
    for (const Event& e : events_of(s.path("t.lcmlog"))) {
        if (e.channel == "TROUPE/WORLD") {
            ASSERT_GT(last.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0);
        }
    }
    EXPECT_EQ(last.header.step, r["steps"].get<std::int64_t>());
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(last.state_hash));
    EXPECT_EQ(std::string(hash), r["state_hash"].get<std::string>());
}

TEST(RecordingScenario, ARecordingOfOtherControllersThanItNamesIsAnErrorAtTheFirstStepTheyPart) {
    Scene s;
    const std::string world = troupe::test::env1_with_limit(s, 30);
    // The server is told Standard; the robots run Timer-based.
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--seed", "4", "--record", s.path("t.trec"), "--record-robots",
                    "standard", "--results", s.path("r.json")},
                   s.log());
    std::vector<std::unique_ptr<Process>> robots;
    for (int i = 0; i < 4; ++i)
        robots.push_back(std::make_unique<Process>(std::vector<std::string>{kBin + "/troupe-robot", "--robot", "robot" + std::to_string(i),
                                                                            "--algorithm", "timer", "--seed", "4", "--lcm-url", s.url()},
                                                   s.log()));
    ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
    for (auto& r : robots) EXPECT_EQ(r->wait_for(10s), 0);
    const auto before = s.log_text().size();
    EXPECT_EQ(run(s, {kBin + "/troupe-view", "export", s.path("t.trec"), "--out", s.path("t.lcmlog")}), 1);
    const std::string why = s.log_text().substr(before);
    EXPECT_NE(why.find("t.trec: the re-simulation diverged from the recording at step "), std::string::npos) << why;
    EXPECT_NE(why.find("recorded robot 0 command"), std::string::npos) << why;
}

TEST(RecordingScenario, TheServerRefusesAReSimulationRecordingItCannotKeepBeforeAnythingRuns) {
    Scene s;
    const std::string world = troupe::test::env1_with_limit(s, 10);
    const std::vector<std::string> base{kBin + "/troupe-server", world, "--lcm-url", s.url(), "--record", s.path("t.trec")};
    auto refusal = [&](std::vector<std::string> args) {
        const auto before = s.log_text().size();
        EXPECT_EQ(run(s, std::move(args), 20s), 2);
        return s.log_text().substr(before);
    };
    EXPECT_NE(refusal(base).find("say which with --record-robots ALGORITHM"), std::string::npos);
    std::vector<std::string> realtime = base;
    realtime.insert(realtime.end(), {"--record-robots", "timer", "--realtime"});
    EXPECT_NE(refusal(realtime).find("needs lock-step"), std::string::npos);
    EXPECT_NE(refusal({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--record", s.path("t.lcmlog"), "--record-robots", "timer"})
                  .find("are for a re-simulation recording (--record FILE.trec)"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(s.path("t.trec")));
}
