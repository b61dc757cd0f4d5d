// Scenario tests of troupe-run: whole experiments of real trials (server and
// robot processes over LCM, each trial in a network namespace of its own).
#include "scenario.hpp"

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/world_snapshot_t.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

using nlohmann::json;
using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

// 2 algorithms x 2 trials of env1, cut short.
std::string small_experiment(const Scene& s, double time_limit_s, int trials = 2) {
    std::ofstream(s.path("exp.yaml")) << "name: small\nworlds: [" << TROUPE_SOURCE_DIR << "/worlds/env1.yaml]\n"
                                      << "algorithms: [standard, timer]\ntrials: " << trials
                                      << "\nbase_seed: 4\ntime_limit_s: " << time_limit_s << "\n";
    return s.path("exp.yaml");
}

int run_experiment(const Scene& s, const std::string& file, const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{kBin + "/troupe-run", "--no-plots", "experiment", file, "--out", s.path(out),
                                  "--port-base", std::to_string(s.port)};
    args.insert(args.end(), extra.begin(), extra.end());
    Process p(args, s.log());
    return p.wait_for(300s);
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::vector<std::string>> rows;
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
        rows.push_back(cells);
    }
    return rows;
}

// The index of a column of a CSV file's header.
std::size_t column(const std::vector<std::vector<std::string>>& rows, const std::string& name) {
    for (std::size_t i = 0; i < rows.at(0).size(); ++i)
        if (rows[0][i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
}

// trials.csv without the wall_time_s column.
std::string without_wall_time(const std::string& path) {
    const auto rows = read_csv(path);
    std::size_t wall = 0;
    for (std::size_t i = 0; i < rows[0].size(); ++i)
        if (rows[0][i] == "wall_time_s") wall = i;
    std::string out;
    for (const auto& r : rows) {
        for (std::size_t i = 0; i < r.size(); ++i)
            if (i != wall) out += r[i] + ",";
        out += "\n";
    }
    return out;
}

// Each trial of the experiment run into lcm/ with its results, and its twin's of inprocess/ (same key).
struct Twins {
    fs::path dir;
    json lcm, inprocess;
};
std::vector<Twins> twin_results(const Scene& s) {
    std::vector<Twins> out;
    for (const auto& entry : fs::directory_iterator(s.path("lcm/trials"))) {
        const fs::path twin = fs::path(s.path("inprocess/trials")) / entry.path().filename();
        EXPECT_TRUE(fs::exists(twin / "results.json")) << twin;
        std::ifstream a_in(entry.path() / "results.json"), b_in(twin / "results.json");
        out.push_back({entry.path(), json::parse(a_in), json::parse(b_in, nullptr, false)});
    }
    return out;
}

}  // namespace

TEST(RunnerScenario, SmallExperimentEndToEndAndTheSummaryMatchesTheTrialFiles) {
    Scene s;
    ASSERT_EQ(run_experiment(s, small_experiment(s, 120), "out"), 0) << s.log_text();
    const auto trials = read_csv(s.path("out/trials.csv"));
    ASSERT_EQ(trials.size(), 1u + 4u);
    // Recompute each cell's mean and sample sd from the per-trial results files.
    std::map<std::string, std::vector<double>> util;
    for (const auto& entry : fs::directory_iterator(s.path("out/trials"))) {
        std::ifstream m(entry.path() / "trial.json"), r(entry.path() / "results.json");
        const json meta = json::parse(m), res = json::parse(r);
        EXPECT_EQ(meta["status"], "ok");
        util[meta["algorithm"]].push_back(res["util_final"]);
    }
    const auto summary = read_csv(s.path("out/summary.csv"));
    ASSERT_EQ(summary.size(), 3u);
    for (std::size_t row = 1; row < summary.size(); ++row) {
        const auto& v = util[summary[row][1]];
        ASSERT_EQ(v.size(), 2u);
        const double mean = (v[0] + v[1]) / 2, sd = std::abs(v[0] - v[1]) / std::sqrt(2.0);
        EXPECT_NEAR(std::stod(summary[row][column(summary, "util_final_mean")]), mean, 1e-3) << summary[row][1];
        EXPECT_NEAR(std::stod(summary[row][column(summary, "util_final_sd")]), sd, 1e-3) << summary[row][1];
        EXPECT_EQ(summary[row][column(summary, "trials_ok")], "2");
        EXPECT_EQ(summary[row][column(summary, "trials_truncated")], "2") << "120 s is not enough to bring every puck home";
        EXPECT_EQ(summary[row][column(summary, "robots")], "4");
    }
    const std::string text = s.text_of("out/summary.md");
    EXPECT_NE(text.find("0 of 2 cells incomplete"), std::string::npos) << text;
}

TEST(RunnerScenario, ResultsDoNotDependOnJobsAndRepeatExactly) {
    Scene s;
    const std::string file = small_experiment(s, 60);
    ASSERT_EQ(run_experiment(s, file, "one", {"--jobs", "1"}), 0) << s.log_text();
    ASSERT_EQ(run_experiment(s, file, "two", {"--jobs", "2"}), 0) << s.log_text();
    const std::string a = without_wall_time(s.path("one/trials.csv")), b = without_wall_time(s.path("two/trials.csv"));
    EXPECT_EQ(a, b);
    EXPECT_EQ(read_csv(s.path("one/trials.csv")).size(), 5u);
}

TEST(RunnerScenario, AnInterruptedRunKeepsItsTrialsAndTheNextRunDoesOnlyTheRest) {
    Scene s;
    const std::string file = small_experiment(s, 300, 3);  // 6 trials
    {
        Process p({kBin + "/troupe-run", "--no-plots", "experiment", file, "--out", s.path("out"), "--jobs", "1",
                   "--port-base", std::to_string(s.port)},
                  s.log());
        // Wait for two finished trials, then interrupt as Ctrl-C would.
        for (int i = 0; i < 1200; ++i) {
            int finished = 0;
            if (fs::exists(s.path("out/trials")))
                for (const auto& e : fs::directory_iterator(s.path("out/trials")))
                    finished += e.path().extension() != ".partial" && fs::exists(e.path() / "trial.json");
            if (finished >= 2) break;
            std::this_thread::sleep_for(50ms);
        }
        p.kill(SIGINT);
        EXPECT_EQ(p.wait_for(30s), 130) << s.log_text();
    }
    int kept = 0;
    for (const auto& e : fs::directory_iterator(s.path("out/trials"))) {
        EXPECT_NE(e.path().extension(), ".partial") << "an unfinished trial was left behind";
        kept += fs::exists(e.path() / "trial.json");
    }
    ASSERT_GE(kept, 2);
    ASSERT_LT(kept, 6);
    const auto log_before = s.log_text().size();
    ASSERT_EQ(run_experiment(s, file, "out", {"--jobs", "1"}), 0) << s.log_text();
    const std::string second = s.log_text().substr(log_before);
    EXPECT_NE(second.find(std::to_string(kept) + " already done, " + std::to_string(6 - kept) + " to run"), std::string::npos)
        << second;
    EXPECT_EQ(read_csv(s.path("out/trials.csv")).size(), 7u);
}

TEST(RunnerScenario, ATrialWhoseRobotIsKilledIsReportedAndTheOthersFinish) {
    Scene s;
    const std::string file = small_experiment(s, 300);
    Process p({kBin + "/troupe-run", "--no-plots", "experiment", file, "--out", s.path("out"), "--jobs", "1",
               "--port-base", std::to_string(s.port)},
              s.log());
    // Kill robot1 of the first trial once it is running (this test's port only:
    // other tests' robots run beside it).
    const std::string pkill = "pkill -KILL -f -- 'troupe-robot --robot robot1 .*:" + std::to_string(s.port) +
                              "[?]ttl' >/dev/null 2>&1";
    bool killed = false;
    for (int i = 0; i < 2000 && !killed; ++i) {
        killed = std::system(pkill.c_str()) == 0;
        if (!killed) std::this_thread::sleep_for(10ms);
    }
    ASSERT_TRUE(killed);
    EXPECT_EQ(p.wait_for(300s), 1) << "an experiment with a failed trial exits 1\n" << s.log_text();
    const auto rows = read_csv(s.path("out/trials.csv"));
    ASSERT_EQ(rows.size(), 5u) << s.log_text();
    int failed = 0, ok = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        failed += rows[i][column(rows, "status")] == "failed";
        ok += rows[i][column(rows, "status")] == "truncated";
    }
    EXPECT_EQ(failed, 1);
    EXPECT_EQ(ok, 3);
    const std::string text = s.text_of("out/summary.md");
    EXPECT_NE(text.find("1 of 2 cells incomplete"), std::string::npos) << text;
    EXPECT_NE(text.find("troupe-robot robot1 died of signal 9"), std::string::npos) << text;
}

TEST(RunnerScenario, TheInProcessEngineEndsEveryTrialInExactlyTheStateOfTheTrialOverLcm) {
    Scene s;
    const std::string file = small_experiment(s, 150);
    ASSERT_EQ(run_experiment(s, file, "lcm"), 0) << s.log_text();
    ASSERT_EQ(run_experiment(s, file, "inprocess", {"--engine", "inprocess"}), 0) << s.log_text();
    int compared = 0;
    for (auto [dir, a, b] : twin_results(s)) {
        EXPECT_EQ(a["mode"], "lockstep");
        EXPECT_EQ(b["mode"], "inprocess");
        // What only the transport knows (wall time, its counters, where the world file was) aside,
        // everything is equal: the trajectory, every deposit, every robot's and puck's record.
        EXPECT_EQ(troupe::test::trial_of(a).dump(1), troupe::test::trial_of(b).dump(1)) << dir.filename();
        EXPECT_GT(a["robots"][0]["steps_reported"].get<int>(), 1000) << "the behaviours came over the wire";
        EXPECT_GE(a["robots"][0]["behaviours"].size(), 2u);
        ++compared;
    }
    EXPECT_EQ(compared, 4);
}

// --spin-us reaches each trial's troupe-server and changes how it waits, not the trial.
TEST(RunnerScenario, TrialsWhoseServersSpinEndInTheStateOfTheInProcessOnes) {
    Scene s;
    const std::string file = small_experiment(s, 150, 1);
    ASSERT_EQ(run_experiment(s, file, "lcm", {"--spin-us", "200", "--jobs", "1"}), 0) << s.log_text();
    ASSERT_EQ(run_experiment(s, file, "inprocess", {"--engine", "inprocess"}), 0) << s.log_text();
    int compared = 0;
    for (auto [dir, a, b] : twin_results(s)) {
        EXPECT_EQ(troupe::test::trial_of(a).dump(1), troupe::test::trial_of(b).dump(1)) << dir.filename();
        ++compared;
    }
    EXPECT_EQ(compared, 2);
    // In process no one waits for a command: the option is refused there, by name.
    EXPECT_EQ(run_experiment(s, file, "refused", {"--engine", "inprocess", "--spin-us", "200"}), 2) << s.log_text();
    EXPECT_NE(s.log_text().find("--spin-us is for --engine lcm"), std::string::npos) << s.log_text();
}

TEST(RunnerScenario, WorldEventsGiveTheSameTrialOverLcmAndInProcess) {
    // Every kind of event, robots killed and started by troupe-run as the server announces them.
    Scene s;
    std::ofstream(s.path("events.yaml")) << R"(events:
  - {at_s: 20, event: robot_fail, robot: robot1, mode: kill}
  - {at_s: 30, event: robot_join, robot: robot4, to: start_line}
  - {at_s: 40, event: robot_recover, robot: robot1}
  - {at_s: 50, event: puck_move, pucks: red, to: random}
  - {at_s: 60, event: puck_add, colour: green, to: random}
  - {at_s: 70, event: puck_remove, pucks: 3}
  - {at_s: 80, event: robot_fail, robot: robot2, mode: stop}
  - {at_s: 120, event: robot_recover, robot: robot2}
)";
    json results[2];
    const char* engines[] = {"lcm", "inprocess"};
    for (int k = 0; k < 2; ++k) {
        Process p({kBin + "/troupe-run", "trial", std::string(TROUPE_SOURCE_DIR) + "/worlds/env1.yaml", "--engine", engines[k],
                   "--algorithm", "timer", "--seed", "5", "--time-limit-s", "200", "--events", s.path("events.yaml"),
                   "--out", s.path(engines[k]), "--lcm-url", s.url()},
                  s.log());
        ASSERT_EQ(p.wait_for(120s), 0) << s.log_text();
        std::ifstream in(s.path(std::string(engines[k]) + "/results.json"));
        results[k] = troupe::test::trial_of(json::parse(in));
    }
    EXPECT_EQ(results[0].dump(1), results[1].dump(1));
    ASSERT_EQ(results[0]["events"].size(), 8u);
    for (const auto& e : results[0]["events"]) EXPECT_TRUE(e["applied"].get<bool>()) << e;
    EXPECT_EQ(results[0]["team_size"], 5);
    EXPECT_EQ(results[0]["robot_detaches"]["robot1"], 1) << "killed at 20 s";
    EXPECT_GT(results[0]["robots"][4]["steps_reported"].get<int>(), 1000) << "robot4 took part from 30 s";
    std::ifstream meta(s.path("lcm/trial.json"));
    const json m = json::parse(meta);
    int killed = 0;
    for (const auto& e : m["exits"]["robots"]) killed += e["killed_by_event"].get<bool>();
    EXPECT_EQ(killed, 1) << "troupe-run killed robot1's process";
    EXPECT_EQ(m["exits"]["robots"].size(), 6u) << "4 robots, robot4 joining, robot1 restarted";
}

TEST(RunnerScenario, TheRecordedSnapshotOfTheStepARobotJoinsShowsItDetachedUntilItsProcessAttaches) {
    // The joined robot has no process yet at the step it enters (troupe-run starts one when it hears
    // the event): the WORLD of that step says so, as every later one does until it attaches.
    Scene s;
    std::ofstream(s.path("events.yaml")) << "events:\n  - {at_s: 3, event: robot_join, robot: robot4, to: start_line}\n";
    Process p({kBin + "/troupe-run", "trial", std::string(TROUPE_SOURCE_DIR) + "/worlds/env1.yaml", "--engine", "lcm",
               "--algorithm", "timer", "--seed", "5", "--time-limit-s", "6", "--events", s.path("events.yaml"), "--record",
               "--out", s.path("lcm"), "--lcm-url", s.url()},
              s.log());
    ASSERT_EQ(p.wait_for(120s), 0) << s.log_text();
    lcm::LogFile log(s.path("lcm/trial.lcmlog"), "r");
    ASSERT_TRUE(log.good());
    std::map<std::int64_t, std::vector<std::int8_t>> status_at;  // step -> robot_status of its WORLD
    while (const lcm::LogEvent* e = log.readNextEvent()) {
        if (e->channel != "TROUPE/WORLD") continue;
        troupe_lcm::world_snapshot_t w;
        ASSERT_GE(w.decode(e->data, 0, e->datalen), 0);
        status_at[w.header.step] = w.robot_status;
    }
    ASSERT_EQ(status_at.count(30), 1u);
    ASSERT_EQ(status_at[30].size(), 5u) << "robot4 is in the world from step 30";
    EXPECT_EQ(status_at[30][4], troupe_lcm::world_snapshot_t::ROBOT_DETACHED);
    EXPECT_EQ(status_at.rbegin()->second[4], troupe_lcm::world_snapshot_t::ROBOT_ATTACHED) << "its process attached later";
    for (int i = 0; i < 4; ++i) EXPECT_EQ(status_at[30][static_cast<std::size_t>(i)], troupe_lcm::world_snapshot_t::ROBOT_ATTACHED);
}

TEST(RunnerScenario, AReadingAndALayoutChangeTheTrialAlikeOverLcmAndInProcess) {
    // A reading of world and parameter keys and a shuffled layout: each engine runs the
    // same changed trial, and it is not the default one.
    Scene s;
    std::ofstream(s.path("exp.yaml")) << "name: readings\nworlds: [" << TROUPE_SOURCE_DIR << "/worlds/env1.yaml]\n"
                                      << "algorithms: [timer]\ntrials: 1\nbase_seed: 4\ntime_limit_s: 150\n"
                                      << "readings:\n  - name: default\n  - name: slow\n"
                                      << "    set: {random_walk.forward_mps: 0.2, robot.max_speed_mps: 0.4, drop_puck.back_off_steps: 0}\n"
                                      << "layouts: [own, 5]\n";
    ASSERT_EQ(run_experiment(s, s.path("exp.yaml"), "lcm"), 0) << s.log_text();
    ASSERT_EQ(run_experiment(s, s.path("exp.yaml"), "inprocess", {"--engine", "inprocess"}), 0) << s.log_text();
    std::set<std::string> hashes;
    int compared = 0;
    for (const auto& [dir, a, b] : twin_results(s)) {
        EXPECT_EQ(a["state_hash"], b["state_hash"]) << dir.filename();
        EXPECT_EQ(a["deposits"], b["deposits"]) << dir.filename();
        hashes.insert(a["state_hash"].get<std::string>());
        std::ifstream meta_in(dir / "trial.json");
        const json meta = json::parse(meta_in);
        if (meta["reading"] == "slow") {
            EXPECT_TRUE(fs::exists(dir / "params.yaml"));
            EXPECT_EQ(meta["settings"]["robot.max_speed_mps"], 0.4);
        }
        ++compared;
    }
    EXPECT_EQ(compared, 4);
    EXPECT_EQ(hashes.size(), 4u) << "each reading and layout is a different trial";
    const auto rows = read_csv(s.path("lcm/summary.csv"));
    ASSERT_EQ(rows.size(), 5u);
    EXPECT_EQ(rows[4][column(rows, "reading")], "slow");
    EXPECT_EQ(rows[4][column(rows, "layout")], "shuffle5");
}

TEST(RunnerScenario, AReadingWhoseKeysCannotHoldTogetherIsRefusedBeforeAnyTrialRuns) {
    // Each key in its range, but the avoidance turn's minimum above its maximum.
    Scene s;
    std::ofstream(s.path("exp.yaml")) << "name: crossed\nworlds: [" << TROUPE_SOURCE_DIR << "/worlds/env1.yaml]\n"
                                      << "algorithms: [timer]\ntrials: 1\nreadings:\n  - name: default\n  - name: crossed\n"
                                      << "    set: {collision_avoidance.turn_rate_min_dps: 50}\n";
    EXPECT_EQ(run_experiment(s, s.path("exp.yaml"), "out", {"--engine", "inprocess"}), 2);
    EXPECT_NE(s.log_text().find("reading crossed"), std::string::npos) << s.log_text();
    EXPECT_NE(s.log_text().find("turn_rate_max_dps must be >= turn_rate_min_dps"), std::string::npos);
    EXPECT_FALSE(fs::exists(s.path("out/trials")));
}

TEST(RunnerScenario, ChaosRobotsAndAServerKilledAtRandomThenResumeCompletesEveryTrialAndChangesNothingFinished) {
    Scene s;
    const std::string file = small_experiment(s, 60, 10);  // 20 trials
    std::map<std::string, std::string> finished;          // key -> its results.json, after the chaotic run
    {
        Process p({kBin + "/troupe-run", "--no-plots", "experiment", file, "--out", s.path("out"), "--jobs", "2",
                   "--port-base", std::to_string(s.port)},
                  s.log());
        // Kill robot processes of this test's trials (their LCM ports) at random, and once a server.
        std::mt19937 chaos(11);  // test input, not simulation randomness
        const std::string ports = "(" + std::to_string(s.port) + "|" + std::to_string(s.port + 1) + ")[?]ttl";
        bool server_killed = false;
        int robots_killed = 0;
        for (int k = 0; k < 400 && p.running(); ++k) {
            std::this_thread::sleep_for(std::chrono::milliseconds(150 + chaos() % 350));
            if (!server_killed && k >= 6) {
                server_killed = std::system(("pkill -KILL -f -- 'troupe-server .*:" + ports + "' >/dev/null 2>&1").c_str()) == 0;
                continue;
            }
            const std::string robot = "robot" + std::to_string(chaos() % 4);
            if (chaos() % 3 == 0 &&
                std::system(("pkill -KILL -f -- 'troupe-robot --robot " + robot + " .*:" + ports + "' >/dev/null 2>&1").c_str()) == 0)
                ++robots_killed;
        }
        EXPECT_EQ(p.wait_for(300s), 1) << "some trials failed under the chaos\n" << s.log_text();
        EXPECT_TRUE(server_killed);
        EXPECT_GT(robots_killed, 0);
        for (const auto& e : fs::directory_iterator(s.path("out/trials")))
            if (e.path().extension() != ".failed" && fs::exists(e.path() / "results.json")) {
                std::ifstream in(e.path() / "results.json");
                finished[e.path().filename().string()] = std::string(std::istreambuf_iterator<char>(in), {});
            }
    }
    ASSERT_LT(finished.size(), 20u) << "the chaos failed no trial";
    ASSERT_EQ(run_experiment(s, file, "out"), 0) << "the resumed run completes\n" << s.log_text();
    const auto rows = read_csv(s.path("out/trials.csv"));
    ASSERT_EQ(rows.size(), 21u);
    for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_NE(rows[i][column(rows, "status")], "failed") << rows[i][column(rows, "key")];
    for (const auto& [key, text] : finished) {
        std::ifstream in(fs::path(s.path("out/trials")) / key / "results.json");
        EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), text) << key << " changed";
    }
}

TEST(RunnerScenario, ShardsMergeIntoTheWholeExperiment) {
    Scene s;
    const std::string file = small_experiment(s, 60);
    ASSERT_EQ(run_experiment(s, file, "s1", {"--shard", "1/2"}), 0) << s.log_text();
    ASSERT_EQ(run_experiment(s, file, "s2", {"--shard", "2/2"}), 0) << s.log_text();
    EXPECT_EQ(read_csv(s.path("s1/trials.csv")).size(), 3u);
    Process merge({kBin + "/troupe-run", "--no-plots", "merge", s.path("s1"), s.path("s2"), "--out", s.path("all")}, s.log());
    ASSERT_EQ(merge.wait_for(60s), 0) << s.log_text();
    ASSERT_EQ(run_experiment(s, file, "whole"), 0) << s.log_text();
    EXPECT_EQ(without_wall_time(s.path("all/trials.csv")), without_wall_time(s.path("whole/trials.csv")));
}

namespace {

// Cuts a file to half its length, as a full disk or an interrupted copy leaves it.
void cut_in_half(const fs::path& file) { fs::resize_file(file, fs::file_size(file) / 2); }

// The trial folders below root/trials (not the .partial ones), by name.
std::vector<fs::path> trial_folders(const std::string& root) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(fs::path(root) / "trials"))
        if (e.is_directory() && e.path().extension() != ".partial") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

// Whether every trial folder below root whose trial.json says ok holds a results.json that parses.
::testing::AssertionResult every_ok_trial_is_whole(const std::string& root) {
    for (const fs::path& t : trial_folders(root)) {
        std::ifstream m(t / "trial.json");
        const json meta = json::parse(m, nullptr, false);
        if (meta.is_discarded()) return ::testing::AssertionFailure() << t << ": trial.json does not parse";
        if (meta["status"] != "ok") continue;
        std::ifstream r(t / "results.json");
        if (!r || json::parse(r, nullptr, false).is_discarded())
            return ::testing::AssertionFailure() << t << ": trial.json says ok beside a results.json cut short";
    }
    return ::testing::AssertionSuccess();
}

std::uintmax_t folder_bytes(const std::string& root) {
    std::uintmax_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(root))
        if (e.is_regular_file()) n += e.file_size();
    return n;
}

}  // namespace

// The folder merged into sits on a small tmpfs (a mount namespace of the test's
// own): the disk fills during the copy. Every trial that arrived is whole, and
// once there is room the same merge gives the source's results, none counted 0.
TEST(RunnerScenario, AMergeOntoAFullDiskLeavesNoHalfTrialAndTheNextMergeRepairsIt) {
    Scene s;
    ASSERT_EQ(run_experiment(s, small_experiment(s, 300, 3), "src", {"--engine", "inprocess"}), 0) << s.log_text();
    const std::uintmax_t bytes = folder_bytes(s.path("src/trials"));
    const std::uintmax_t disk = std::max<std::uintmax_t>(16384, bytes / 2 / 4096 * 4096);
    fs::create_directories(s.path("disk"));
    std::ofstream(s.path("merge.sh")) << "set -u\n"
        << "mount -t tmpfs -o size=" << disk << " tmpfs \"$1\" || exit 90\n"
        << "\"$2\" --no-plots merge \"$3\" --out \"$1/m\"; echo $? > \"$4/rc-full\"\n"
        << "cp -a \"$1/m\" \"$4/after-full\"\n"
        << "mount -o remount,size=64m \"$1\" || exit 91\n"
        << "\"$2\" --no-plots merge \"$3\" --out \"$1/m\"; echo $? > \"$4/rc-room\"\n"
        << "cp -a \"$1/m\" \"$4/after-room\"\n";
    Process p({"/usr/bin/unshare", "-m", "/bin/sh", s.path("merge.sh"), s.path("disk"), kBin + "/troupe-run", s.path("src"),
               s.dir.string()},
              s.log());
    ASSERT_EQ(p.wait_for(120s), 0) << "the mount namespace and tmpfs (root is needed)\n" << s.log_text();
    EXPECT_EQ(s.text_of("rc-full"), "1\n") << "a merge that could not copy fails\n" << s.log_text();
    EXPECT_NE(s.log_text().find("No space left on device"), std::string::npos) << s.log_text();
    ASSERT_TRUE(fs::exists(s.path("after-full/trials")));
    EXPECT_LT(trial_folders(s.path("after-full")).size(), trial_folders(s.path("src")).size()) << "the disk was not full";
    EXPECT_TRUE(every_ok_trial_is_whole(s.path("after-full")));
    for (const auto& e : fs::directory_iterator(s.path("after-full/trials")))
        EXPECT_EQ(e.path().extension(), "") << "a temporary copy was left behind: " << e.path();
    EXPECT_EQ(s.text_of("rc-room"), "0\n") << s.log_text();
    EXPECT_EQ(without_wall_time(s.path("after-room/trials.csv")), without_wall_time(s.path("src/trials.csv")));
}

TEST(RunnerScenario, ASourceTrialWithCutShortResultsIsLeftOutOfAMergeNotCountedAsZero) {
    Scene s;
    ASSERT_EQ(run_experiment(s, small_experiment(s, 300), "src", {"--engine", "inprocess"}), 0) << s.log_text();
    const fs::path cut = trial_folders(s.path("src")).at(0);
    cut_in_half(cut / "results.json");
    Process merge({kBin + "/troupe-run", "--no-plots", "merge", s.path("src"), "--out", s.path("m")}, s.log());
    EXPECT_EQ(merge.wait_for(60s), 1) << "a merge that left a trial out says so\n" << s.log_text();
    EXPECT_NE(s.log_text().find("leaving out " + cut.string() + ": trial.json says ok but results.json does not parse"),
              std::string::npos)
        << s.log_text();
    EXPECT_FALSE(fs::exists(fs::path(s.path("m/trials")) / cut.filename()));
    const auto rows = read_csv(s.path("m/trials.csv"));
    ASSERT_EQ(rows.size(), 1u + 3u) << "the three whole trials, and not the cut one";
    for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_NE(rows[i][column(rows, "key")], cut.filename().string());
}

// A folder merged into by a merge that was cut short (as one before whole-folder copies could leave it).
TEST(RunnerScenario, ADestinationTrialWithCutShortResultsIsReplacedByTheNextMerge) {
    Scene s;
    ASSERT_EQ(run_experiment(s, small_experiment(s, 300), "src", {"--engine", "inprocess"}), 0) << s.log_text();
    const fs::path half = fs::path(s.path("m/trials")) / trial_folders(s.path("src")).at(1).filename();
    fs::create_directories(half.parent_path());
    fs::copy(trial_folders(s.path("src")).at(1), half, fs::copy_options::recursive);
    cut_in_half(half / "results.json");
    Process merge({kBin + "/troupe-run", "--no-plots", "merge", s.path("src"), "--out", s.path("m")}, s.log());
    ASSERT_EQ(merge.wait_for(60s), 0) << s.log_text();
    EXPECT_TRUE(every_ok_trial_is_whole(s.path("m")));
    EXPECT_EQ(without_wall_time(s.path("m/trials.csv")), without_wall_time(s.path("src/trials.csv")));
}

// What experiment's resume sees: a trial whose results.json was cut short is not done, and is run again.
TEST(RunnerScenario, ATrialWithCutShortResultsIsNotDoneAndTheNextRunRedoesIt) {
    Scene s;
    const std::string file = small_experiment(s, 300);
    ASSERT_EQ(run_experiment(s, file, "out", {"--engine", "inprocess"}), 0) << s.log_text();
    const fs::path cut = trial_folders(s.path("out")).at(0);
    const std::string whole = Scene::text_of_file((cut / "results.json").string());
    cut_in_half(cut / "results.json");
    const auto log_before = s.log_text().size();
    ASSERT_EQ(run_experiment(s, file, "out", {"--engine", "inprocess"}), 0) << s.log_text();
    const std::string second = s.log_text().substr(log_before);
    EXPECT_NE(second.find("3 already done, 1 to run"), std::string::npos) << second;
    const json again = json::parse(Scene::text_of_file((cut / "results.json").string()));
    EXPECT_EQ(again["state_hash"], json::parse(whole)["state_hash"]) << "the trial run again is the same trial";
}

// troupe-run started with umask 000: the folders and files of an experiment over LCM
// (its own, the server's results, the logs) are still not writable by others.
TEST(RunnerScenario, UnderUmaskZeroNothingTheRunnerWritesIsWritableByOthers) {
    Scene s;
    std::ofstream(s.path("exp.yaml")) << "name: one\nworlds: [" << TROUPE_SOURCE_DIR << "/worlds/env1.yaml]\n"
                                      << "algorithms: [timer]\ntrials: 1\nbase_seed: 4\ntime_limit_s: 30\n";
    Process p({"/bin/sh", "-c", "umask 000 && exec \"$0\" \"$@\"", kBin + "/troupe-run", "--no-plots", "experiment",
               s.path("exp.yaml"), "--out", s.path("out"), "--port-base", std::to_string(s.port)},
              s.log());
    ASSERT_EQ(p.wait_for(120s), 0) << s.log_text();
    int seen = 0;
    for (const auto& e : fs::recursive_directory_iterator(s.path("out"))) {
        const auto mode = static_cast<unsigned>(fs::symlink_status(e.path()).permissions());
        EXPECT_EQ(mode & 022u, 0u) << e.path() << " has mode " << std::oct << mode;
        ++seen;
    }
    EXPECT_GE(seen, 6) << "trials/, the trial's folder, results.json, trial.json, trial.log, trials.csv, ...";
}

namespace {

// A /proc file's text, or "" when its process ended before or while it was read (the
// kernel then fails the read with ESRCH, which an ifstream reports by throwing).
std::string proc_text(const fs::path& path) {
    try {
        return Scene::text_of_file(path.string());
    } catch (const std::exception&) {
        return {};
    }
}

// The pids of troupe-server and troupe-robot processes (with runners: troupe-run trial too)
// whose command line holds marker, alive (not zombies).
std::set<pid_t> trial_processes(const std::string& marker, bool with_runners = false) {
    std::set<pid_t> out;
    for (const auto& e : fs::directory_iterator("/proc")) {
        const std::string name = e.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        std::string cmdline = proc_text(e.path() / "cmdline");
        std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
        const bool ours = cmdline.find(marker) != std::string::npos &&
                          (cmdline.find("/troupe-server ") != std::string::npos || cmdline.find("/troupe-robot ") != std::string::npos ||
                           (with_runners && cmdline.find("/troupe-run trial ") != std::string::npos));
        const std::string stat = proc_text(e.path() / "stat");
        const auto paren = stat.rfind(')');
        const bool zombie = paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] == 'Z';
        if (ours && !zombie) out.insert(std::stoi(name));
    }
    return out;
}

bool any_file_named(const std::string& root, const std::string& name) {
    for (const auto& e : fs::recursive_directory_iterator(root))
        if (e.path().filename() == name) return true;
    return false;
}

}  // namespace

// SIGKILL leaves troupe-run no time to clean up: the kernel ends its server and
// robots with it, and the trial's secret was never a file on disk.
TEST(RunnerScenario, ASigkilledRunnerTakesItsServerAndRobotsWithItAndLeavesNoSecret) {
    Scene s;
    const std::string url = s.url();
    // Robots that crawl and a long time limit: the trial runs for minutes unless it is killed.
    Process run({kBin + "/troupe-run", "trial", troupe::test::kEnv1, "--algorithm", "timer", "--seed", "3", "--set",
                 "robot.max_speed_mps=0.01", "--set", "time_limit_s=100000", "--out", s.path("trial"), "--lcm-url", url},
                s.log());
    std::set<pid_t> seen;
    for (int i = 0; i < 1000 && seen.size() < 5; ++i) {
        seen = trial_processes(url);
        std::this_thread::sleep_for(10ms);
    }
    ASSERT_EQ(seen.size(), 5u) << "the server and four robots\n" << s.log_text();
    std::this_thread::sleep_for(500ms);  // the trial under way
    EXPECT_TRUE(run.running());
    EXPECT_FALSE(any_file_named(s.path("trial"), "secret")) << "the secret is not on disk even while the trial runs";
    run.kill(SIGKILL);  // troupe-run alone: its children are in process groups of their own
    EXPECT_EQ(run.wait_for(5s), 128 + SIGKILL);
    std::set<pid_t> left = trial_processes(url);
    for (int i = 0; i < 500 && !left.empty(); ++i) {
        std::this_thread::sleep_for(10ms);
        left = trial_processes(url);
    }
    EXPECT_TRUE(left.empty()) << left.size() << " of the trial's processes outlived troupe-run";
    for (const pid_t pid : left) ::kill(pid, SIGKILL);  // only those this test started
    EXPECT_FALSE(any_file_named(s.path("trial"), "secret"));
    EXPECT_FALSE(fs::exists(s.path("trial/results.json"))) << "the server ran on to the trial's end";
}

// The same through experiment: its troupe-run trial process (in a network
// namespace of its own) dies with it, and so that trial's server and robots.
TEST(RunnerScenario, ASigkilledExperimentLeavesNoTrialRunning) {
    Scene s;
    std::ofstream(s.path("exp.yaml")) << "name: slow\nworlds: [" << TROUPE_SOURCE_DIR << "/worlds/env1.yaml]\n"
                                      << "algorithms: [timer]\ntrials: 1\nbase_seed: 4\ntime_limit_s: 100000\n"
                                      << "readings: [{name: crawl, set: {robot.max_speed_mps: 0.01}}]\n";
    const std::string marker = ":" + std::to_string(s.port) + "?ttl=0";
    Process run({kBin + "/troupe-run", "--no-plots", "experiment", s.path("exp.yaml"), "--out", s.path("out"), "--port-base",
                 std::to_string(s.port), "--jobs", "1"},
                s.log());
    std::set<pid_t> seen;
    for (int i = 0; i < 1000 && seen.size() < 5; ++i) {
        seen = trial_processes(marker);
        std::this_thread::sleep_for(10ms);
    }
    ASSERT_EQ(seen.size(), 5u) << s.log_text();
    std::this_thread::sleep_for(300ms);  // the trial under way
    EXPECT_TRUE(run.running());
    run.kill(SIGKILL);
    EXPECT_EQ(run.wait_for(5s), 128 + SIGKILL);
    std::set<pid_t> left = trial_processes(marker, true);
    for (int i = 0; i < 500 && !left.empty(); ++i) {
        std::this_thread::sleep_for(10ms);
        left = trial_processes(marker, true);
    }
    EXPECT_TRUE(left.empty()) << left.size() << " of the trial's processes (its troupe-run trial among them) outlived troupe-run";
    for (const pid_t pid : left) ::kill(pid, SIGKILL);
    EXPECT_FALSE(any_file_named(s.path("out"), "secret"));
}

// A running trial shows the simulated time it has reached in its folder
// (progress.json, for the experiment's progress line), over LCM from the
// server's STATUS and in process from the engine, and takes it away at its end.
TEST(RunnerScenario, ARunningTrialShowsTheSimulatedTimeItHasReachedAndTakesItAwayAtItsEnd) {
    Scene s;
    for (const std::string engine : {"lcm", "inprocess"}) {
        const std::string dir = s.path("trial-" + engine);
        // env4 with Probabilistic runs long (its relays): seconds of wall time on either engine.
        Process p({kBin + "/troupe-run", "--no-plots", "trial", std::string(TROUPE_SOURCE_DIR) + "/worlds/env4.yaml", "--engine", engine,
                   "--algorithm", "probabilistic", "--seed", "2007", "--time-limit-s", engine == "lcm" ? "1500" : "20000", "--out", dir,
                   "--lcm-url", s.url()},
                  s.log());
        double seen_s = 0;
        int readings = 0;
        while (p.running()) {
            std::ifstream in(fs::path(dir) / "progress.json");
            const json j = in ? json::parse(in, nullptr, false) : json();
            if (j.is_object() && j.contains("sim_time_s")) {
                const double t = j["sim_time_s"].get<double>();
                EXPECT_GE(t, seen_s) << engine << ": simulated time does not go back";
                seen_s = std::max(seen_s, t);
                ++readings;
            }
            std::this_thread::sleep_for(20ms);
        }
        ASSERT_EQ(p.wait_for(0ms), 0) << s.log_text();
        EXPECT_GT(readings, 0) << engine;
        EXPECT_GT(seen_s, 0) << engine;
        std::ifstream r(fs::path(dir) / "results.json");
        const json results = json::parse(r);
        EXPECT_LE(seen_s, results["sim_time_s"].get<double>()) << engine;
        EXPECT_FALSE(fs::exists(fs::path(dir) / "progress.json")) << engine << ": the progress file outlived its trial";
    }
}

// The progress line of an experiment in process with a long tail (env1's short
// trials, then env4's long ones): it counts the work, ends at 100 % and leaves
// no progress file behind.
TEST(RunnerScenario, TheProgressLineCountsWorkAndEndsAtAllOfIt) {
    Scene s;
    std::ofstream(s.path("exp.yaml")) << "name: tail\nworlds: [" << TROUPE_SOURCE_DIR << "/worlds/env1.yaml, " << TROUPE_SOURCE_DIR
                                      << "/worlds/env4.yaml]\nalgorithms: [probabilistic]\ntrials: 2\nbase_seed: 2007\n";
    ASSERT_EQ(run_experiment(s, s.path("exp.yaml"), "out", {"--engine", "inprocess", "--jobs", "1"}), 0) << s.log_text();
    std::vector<std::string> lines;
    std::istringstream log(s.log_text());
    for (std::string line; std::getline(log, line);)
        if (line.find(" done, ") != std::string::npos && line.find("ETA") != std::string::npos) lines.push_back(line);
    ASSERT_GE(lines.size(), 4u) << s.log_text();
    bool estimated = false;
    for (const std::string& line : lines) {
        EXPECT_NE(line.find(" of the work, elapsed "), std::string::npos) << line;
        // Once a trial has ended, lengths are known and the ETA is a time.
        if (line.find("] 0/4 done") == std::string::npos) {
            EXPECT_EQ(line.find("ETA ?"), std::string::npos) << line;
            estimated = true;
        }
    }
    EXPECT_TRUE(estimated);
    EXPECT_NE(lines.back().find("4/4 done, 0 running, 0 failed, 100 % of the work"), std::string::npos) << lines.back();
    EXPECT_NE(lines.back().find("ETA 0m00s"), std::string::npos) << lines.back();
    for (const auto& e : fs::recursive_directory_iterator(s.path("out/trials")))
        EXPECT_NE(e.path().filename(), "progress.json") << e.path();
    // The env4 trials are the longer: the work of the two env1 trials is well under half.
    const auto trials = read_csv(s.path("out/trials.csv"));
    double env1_s = 0, all_s = 0;
    for (std::size_t row = 1; row < trials.size(); ++row) {
        const double t = std::stod(trials[row][column(trials, "sim_time_s")]);
        all_s += t;
        if (trials[row][column(trials, "world")] == "env1") env1_s += t;
    }
    EXPECT_LT(env1_s, all_s / 2);

    // Run again into a folder beside it: the lengths (and, the engine the same, the speeds)
    // are known from the first, so even the first line has an ETA.
    const auto log_before = s.log_text().size();
    ASSERT_EQ(run_experiment(s, s.path("exp.yaml"), "again", {"--engine", "inprocess", "--jobs", "1"}), 0) << s.log_text();
    const std::string again = s.log_text().substr(log_before);
    EXPECT_NE(again.find("lengths of 4 trials to run known from results beside"), std::string::npos) << again;
    const std::size_t first = again.find("] 0/4 done, 1 running");
    ASSERT_NE(first, std::string::npos) << again;
    const std::string first_line = again.substr(first, again.find('\n', first) - first);
    EXPECT_EQ(first_line.find("ETA ?"), std::string::npos) << first_line;
    EXPECT_NE(first_line.find(" 0 % of the work"), std::string::npos) << first_line;

    // A folder named with a trailing "/" looks beside itself too, not inside.
    const auto before_third = s.log_text().size();
    ASSERT_EQ(run_experiment(s, s.path("exp.yaml"), "third/", {"--engine", "inprocess", "--jobs", "1"}), 0) << s.log_text();
    EXPECT_NE(s.log_text().substr(before_third).find("lengths of 4 trials to run known from results beside"), std::string::npos)
        << s.log_text().substr(before_third);
}
