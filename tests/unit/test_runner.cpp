// The experiment runner's pure parts: experiment files and their errors,
// matrix and seed expansion, resume keys, shards, and summaries.
#include "experiment.hpp"
#include "score_worker.hpp"
#include "summary.hpp"
#include "trial_runner.hpp"

#include "param_keys.hpp"
#include "params.hpp"
#include "world_keys.hpp"
#include "world_loader.hpp"
#include "special_files.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

using namespace troupe::run;
namespace fs = std::filesystem;

namespace {

const std::string kWorlds = std::string(TROUPE_SOURCE_DIR) + "/worlds";

std::string experiment_text(const std::string& algorithms = "[standard, timer]", const std::string& extra = "") {
    return "name: t\nworlds: [env1.yaml, env2.yaml]\nalgorithms: " + algorithms + "\ntrials: 3\nbase_seed: 9\n" + extra;
}

std::string error_of(const std::string& text) {
    try {
        load_experiment_text(text, "exp.yaml", kWorlds);
    } catch (const ExperimentFileError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(ExperimentFile, LoadsAndResolvesPathsAgainstItsFolder) {
    const ExperimentDef e = load_experiment_text(experiment_text(), "exp.yaml", kWorlds);
    EXPECT_EQ(e.name, "t");
    ASSERT_EQ(e.worlds.size(), 2u);
    EXPECT_EQ(e.worlds[0], (fs::path(kWorlds) / "env1.yaml").lexically_normal().string());
    EXPECT_EQ(e.algorithms, (std::vector<std::string>{"standard", "timer"}));
    EXPECT_EQ(e.params, (std::vector<std::string>{""}));
    EXPECT_EQ(e.trials, 3);
    EXPECT_EQ(e.base_seed, 9u);
}

TEST(ExperimentFile, TheStudysExperimentShipsAsAFile) {
    const ExperimentDef e = load_experiment_file(std::string(TROUPE_SOURCE_DIR) + "/tools/experiments/paper.yaml");
    EXPECT_EQ(e.worlds.size(), 4u);
    EXPECT_EQ(e.algorithms.size(), 3u);
    EXPECT_EQ(e.trials, 5);
    EXPECT_EQ(expand(e, "v").size(), 60u);
}

TEST(ExperimentFile, Errors) {
    EXPECT_NE(error_of(experiment_text("[standard]", "trails: 5\n")).find("exp.yaml:6:1: trails: unknown key"), std::string::npos)
        << error_of(experiment_text("[standard]", "trails: 5\n"));
    EXPECT_NE(error_of(experiment_text("[standard, greedy]")).find("unknown algorithm 'greedy'"), std::string::npos);
    EXPECT_NE(error_of("name: t\nalgorithms: [timer]\n").find("worlds: missing"), std::string::npos);
    EXPECT_NE(error_of("name: t\nworlds: [nope.yaml]\nalgorithms: [timer]\n").find("no such world file"), std::string::npos);
    EXPECT_NE(error_of(experiment_text("[timer]", "").replace(experiment_text("[timer]", "").find("trials: 3"), 9, "trials: 0"))
                  .find("trials: must be > 0"), std::string::npos);
    EXPECT_NE(error_of("name: a b\nworlds: [env1.yaml]\nalgorithms: [timer]\n").find("name: may hold only"), std::string::npos);
    EXPECT_NE(error_of(experiment_text("[timer]", "params: [missing.yaml]\n")).find("no such parameter file"), std::string::npos);
    EXPECT_NE(error_of("name: t\nworlds: env1.yaml\nalgorithms: [timer]\n").find("must be a non-empty list"), std::string::npos);
}

TEST(Expansion, EveryCellGetsItsTrialsInAFixedOrder) {
    const auto trials = expand(load_experiment_text(experiment_text(), "exp.yaml", kWorlds), "v1");
    ASSERT_EQ(trials.size(), 2u * 2u * 3u);
    EXPECT_EQ(trials[0].world_name, "env1");
    EXPECT_EQ(trials[0].algorithm, "standard");
    EXPECT_EQ(trials[2].trial, 2);
    EXPECT_EQ(trials[3].algorithm, "timer");
    EXPECT_EQ(trials[6].world_name, "env2");
    std::set<std::uint64_t> seeds;
    std::set<std::string> keys;
    for (std::size_t i = 0; i < trials.size(); ++i) {
        EXPECT_EQ(trials[i].index, i);
        seeds.insert(trials[i].seed);
        keys.insert(trials[i].key);
    }
    EXPECT_EQ(seeds.size(), trials.size());
    EXPECT_EQ(keys.size(), trials.size());
}

TEST(Expansion, SeedsDependOnTheCellNotOnItsPositionInTheFile) {
    const auto a = expand(load_experiment_text(experiment_text("[standard, timer]"), "exp.yaml", kWorlds), "v1");
    const auto b = expand(load_experiment_text(experiment_text("[timer, standard]"), "exp.yaml", kWorlds), "v1");
    for (const TrialSpec& x : a)
        for (const TrialSpec& y : b)
            if (x.cell() == y.cell() && x.trial == y.trial) {
                EXPECT_EQ(x.seed, y.seed);
                EXPECT_EQ(x.key, y.key);
            }
    const auto c = expand(load_experiment_text(experiment_text("[standard, timer]").replace(
                                                   experiment_text().find("base_seed: 9"), 12, "base_seed: 8"),
                                               "exp.yaml", kWorlds),
                          "v1");
    EXPECT_NE(a[0].seed, c[0].seed);
}

TEST(Expansion, ResumeKeysChangeWithTheWorldFileAndTheVersion) {
    const fs::path dir = fs::temp_directory_path() / ("troupe-keys-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    fs::copy_file(kWorlds + "/env1.yaml", dir / "env1.yaml", fs::copy_options::overwrite_existing);
    const std::string text = "name: t\nworlds: [env1.yaml]\nalgorithms: [timer]\ntrials: 1\n";
    const std::string before = expand(load_experiment_text(text, "e.yaml", dir.string()), "v1")[0].key;
    EXPECT_EQ(before, expand(load_experiment_text(text, "e.yaml", dir.string()), "v1")[0].key);
    EXPECT_NE(before, expand(load_experiment_text(text, "e.yaml", dir.string()), "v2")[0].key);
    std::ofstream(dir / "env1.yaml", std::ios::app) << "# changed\n";
    EXPECT_NE(before, expand(load_experiment_text(text, "e.yaml", dir.string()), "v1")[0].key);
    fs::remove_all(dir);
}

TEST(Expansion, TeamSizesAreAnotherAxisAndTheDefaultKeepsItsSeeds) {
    const auto plain = expand(load_experiment_text(experiment_text("[timer]"), "exp.yaml", kWorlds), "v1");
    const auto sizes = expand(load_experiment_text(experiment_text("[timer]", "robots: [0, 2, 8]\n"), "exp.yaml", kWorlds), "v1");
    ASSERT_EQ(sizes.size(), plain.size() * 3);
    EXPECT_EQ(sizes[0].team_size, 4);  // env1's own four robots
    EXPECT_EQ(sizes[3].team_size, 2);
    EXPECT_EQ(sizes[6].team_size, 8);
    EXPECT_EQ(sizes[0].seed, plain[0].seed);  // adding sizes leaves the world's own team's trials alone
    EXPECT_EQ(sizes[0].key, plain[0].key);
    EXPECT_NE(sizes[3].seed, sizes[0].seed);
    EXPECT_NE(sizes[3].cell(), sizes[0].cell());
    EXPECT_NE(error_of(experiment_text("[timer]", "robots: [4, -1]\n")).find("robots: must be from 0 to 100000"), std::string::npos);
}

TEST(Expansion, ReadingsAndLayoutsAreAxesThatShareTheirSeeds) {
    const std::string axes =
        "readings:\n  - name: default\n  - name: slow\n    set: {random_walk.forward_mps: 0.2, robot.max_speed_mps: 0.4}\n"
        "layouts: [own, 3]\n";
    const auto plain = expand(load_experiment_text(experiment_text("[timer]"), "exp.yaml", kWorlds), "v1");
    const auto both = expand(load_experiment_text(experiment_text("[timer]", axes), "exp.yaml", kWorlds), "v1");
    ASSERT_EQ(both.size(), plain.size() * 4);
    // env1: default/own t0..2, default/shuffle3 t0..2, slow/own, slow/shuffle3; then env2.
    EXPECT_EQ(both[0].reading, "default");
    EXPECT_EQ(both[3].layout, 3);
    EXPECT_EQ(both[6].reading, "slow");
    ASSERT_EQ(both[6].settings.size(), 2u);
    EXPECT_EQ(both[6].settings[0].key, "random_walk.forward_mps");
    EXPECT_DOUBLE_EQ(both[6].settings[1].value, 0.4);
    // The same draws in every reading and layout, so they compare trial by trial...
    for (int t = 0; t < 3; ++t) {
        EXPECT_EQ(both[static_cast<std::size_t>(t)].seed, plain[static_cast<std::size_t>(t)].seed);
        EXPECT_EQ(both[static_cast<std::size_t>(3 + t)].seed, plain[static_cast<std::size_t>(t)].seed);
        EXPECT_EQ(both[static_cast<std::size_t>(9 + t)].seed, plain[static_cast<std::size_t>(t)].seed);
    }
    // ...but each its own cell and resume key.
    std::set<std::string> keys, cells;
    for (const TrialSpec& t : both) { keys.insert(t.key); cells.insert(t.cell()); }
    EXPECT_EQ(keys.size(), both.size());
    EXPECT_EQ(cells.size(), both.size() / 3);
    EXPECT_EQ(both[9].cell(), "env1/timer/default/4/reading=slow/shuffle3");
}

TEST(ExperimentFile, ReadingAndLayoutErrorsNameTheKey) {
    EXPECT_NE(error_of(experiment_text("[timer]", "readings:\n  - name: x\n    set: {robot.speed: 1}\n"))
                  .find("readings[0].set.robot.speed: 'robot.speed' is neither a world key"), std::string::npos)
        << error_of(experiment_text("[timer]", "readings:\n  - name: x\n    set: {robot.speed: 1}\n"));
    EXPECT_NE(error_of(experiment_text("[timer]", "readings:\n  - name: x\n    set: {probabilistic.p_drop.blue: 1.5}\n"))
                  .find("must be from 0 to 1 (got 1.5)"), std::string::npos);
    EXPECT_NE(error_of(experiment_text("[timer]", "readings:\n  - name: x\n    set: {drop_puck.back_off_steps: 2.5}\n"))
                  .find("must be a whole number"), std::string::npos);
    EXPECT_NE(error_of(experiment_text("[timer]", "readings:\n  - name: x\n  - name: x\n")).find("'x' is used twice"),
              std::string::npos);
    EXPECT_NE(error_of(experiment_text("[timer]", "readings:\n  - set: {robot.mass_kg: 3}\n")).find("readings[0].name: missing"),
              std::string::npos);
    EXPECT_NE(error_of(experiment_text("[timer]", "layouts: [own, -2]\n")).find("layouts[1]: must be 'own' or a shuffle seed"),
              std::string::npos);
    EXPECT_NE(error_of(experiment_text("[timer]", "layouts: [4, 4]\n")).find("'4' is used twice"), std::string::npos);
    EXPECT_NE(error_of(experiment_text("[timer]", "time_limit_s: 100\nreadings:\n  - name: h\n    set: {time_limit_s: 50}\n"))
                  .find("the experiment sets time_limit_s already"), std::string::npos);
    EXPECT_THROW(parse_setting("laser.samples"), std::invalid_argument);
    EXPECT_THROW(parse_setting("laser.samples=ten"), std::invalid_argument);
    EXPECT_EQ(parse_setting("laser.samples=90").value, 90.0);
}

TEST(TrialFiles, AReadingAndALayoutAreWrittenIntoTheTrialsOwnWorldAndParameterFiles) {
    const fs::path dir = fs::temp_directory_path() / ("troupe-reading-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    TrialSpec spec;
    spec.world = kWorlds + "/env1.yaml";
    spec.reading = "slow";
    spec.settings = {{"random_walk.forward_mps", 0.2}, {"gripper.paddle_time_s", 0.6}, {"timer.alarm_steps.blue", 2000}};
    spec.layout = 7;
    std::vector<std::string> names;
    const std::string world = prepare_world(spec, dir.string(), names);
    EXPECT_EQ(names.size(), 4u);
    const troupe::WorldDef w = troupe::load_world_file(world);
    EXPECT_DOUBLE_EQ(w.gripper.paddle_time_s, 0.6);
    // The grid of env1 with its colours shuffled by seed 7, not by env1's own 11.
    const troupe::WorldDef own = troupe::load_world_file(spec.world);
    ASSERT_EQ(w.pucks.size(), own.pucks.size());
    bool differs = false;
    for (std::size_t i = 0; i < w.pucks.size(); ++i) {
        EXPECT_DOUBLE_EQ(w.pucks[i].x_m, own.pucks[i].x_m);
        differs = differs || w.pucks[i].colour != own.pucks[i].colour;
    }
    EXPECT_TRUE(differs);
    const troupe::client::ControllerParams p = troupe::client::load_params_file(prepare_params(spec, dir.string()));
    EXPECT_DOUBLE_EQ(p.random_walk.forward_mps, 0.2);
    EXPECT_EQ(troupe::client::find_param_key("timer.alarm_steps.blue")->get(p), 2000);
    TrialSpec plain;
    plain.world = spec.world;
    EXPECT_EQ(prepare_world(plain, dir.string(), names), plain.world);  // nothing set: the world's own file
    EXPECT_EQ(prepare_params(plain, dir.string()), "");
    fs::remove_all(dir);
}

TEST(Shards, EveryTrialRunsInExactlyOneShard) {
    const auto trials = expand(load_experiment_text(experiment_text(), "exp.yaml", kWorlds), "v1");
    for (int n = 1; n <= 5; ++n) {
        std::multiset<std::string> seen;
        for (int k = 1; k <= n; ++k)
            for (const TrialSpec& t : shard(trials, k, n)) seen.insert(t.key);
        EXPECT_EQ(seen.size(), trials.size()) << n;
        for (const TrialSpec& t : trials) EXPECT_EQ(seen.count(t.key), 1u);
    }
    EXPECT_EQ(parse_shard("2/8"), (std::pair<int, int>{2, 8}));
    EXPECT_THROW(parse_shard("0/8"), std::invalid_argument);
    EXPECT_THROW(parse_shard("9/8"), std::invalid_argument);
    EXPECT_THROW(parse_shard("2-8"), std::invalid_argument);
    EXPECT_THROW(parse_shard("2/8x"), std::invalid_argument);
}

namespace {
TrialRecord record(const std::string& world, const std::string& alg, double util, const std::string& status = "ok",
                   const std::string& outcome = "done") {
    TrialRecord r;
    r.world_name = world;
    r.algorithm = alg;
    r.params = "default";
    r.util_final = util;
    r.run_status = status;
    r.outcome = outcome;
    r.pucks_home = 10;
    r.robots = 4;
    return r;
}
}  // namespace

TEST(Summary, MeanAndSampleStandardDeviationPerCell) {
    std::vector<TrialRecord> records{record("env1", "timer", 10), record("env1", "timer", 20),
                                     record("env1", "timer", 30, "ok", "truncated"), record("env1", "standard", 50),
                                     record("env1", "standard", 0, "failed", "")};
    records[0].util_at = {{1800.0, 4.0}};
    records[1].util_at = {{1800.0, 8.0}, {3600.0, 20.0}};
    records[2].stalled = true;
    records[2].longest_gap_s = 2500;
    const auto cells = summarise(records, {{cell_name("env1", "standard", "default", 4), 2}});
    ASSERT_EQ(cells.size(), 2u);
    EXPECT_EQ(cells[0].algorithm, "timer");
    EXPECT_DOUBLE_EQ(cells[0].util_mean, 20.0) << "a truncated trial counts as it stands";
    EXPECT_DOUBLE_EQ(cells[0].util_sd, 10.0);
    EXPECT_EQ(cells[0].expected, 3);
    EXPECT_EQ(cells[0].done, 2);
    EXPECT_EQ(cells[0].truncated, 1);
    EXPECT_EQ(cells[0].stalled, 1);
    EXPECT_DOUBLE_EQ(cells[0].util_at_mean.at(1800.0), 6.0);
    EXPECT_DOUBLE_EQ(cells[0].util_at_mean.at(3600.0), 20.0);
    EXPECT_EQ(cells[1].ok, 1);
    EXPECT_EQ(cells[1].failed, 1);
    EXPECT_EQ(cells[1].expected, 2);
    EXPECT_DOUBLE_EQ(cells[1].util_sd, 0.0);
    EXPECT_NE(summary_table(cells).find("1 of 2 cells incomplete; 1 with a trial flagged"), std::string::npos)
        << summary_table(cells);
    const std::string md = summary_markdown("x", cells, records, {});
    EXPECT_NE(md.find("| env1 | timer | default | 4 | 3/3 | 2 | 1 | 20.0 ± 10.0 | 6.0 | 20.0 |"), std::string::npos) << md;
    EXPECT_NE(md.find("2500 s without a deposit; truncated"), std::string::npos) << md;
    EXPECT_NE(summary_csv(cells).find("trials_done,trials_truncated,trials_failed,util_final_mean,util_final_sd,"
                                      "util_1800s_mean,util_3600s_mean"),
              std::string::npos);
}

TEST(Summary, ReadsATrialFolderAndCountsOutOfOrderDeposits) {
    const fs::path dir = fs::temp_directory_path() / ("troupe-trial-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "trial.json") << R"({"key": "k", "index": 3, "world_name": "env1", "algorithm": "timer",
        "params": "", "trial": 1, "seed": 5, "robots": 4, "engine": "inprocess", "status": "ok", "reason": ""})";
    // Totals 1 red, 1 green, 1 blue: blue first (out of order), red, green (in order).
    std::ofstream(dir / "results.json") << R"({"status": "done", "util_final": 50.0, "steps": 100, "sim_time_s": 10.0,
        "wall_time_s": 0.5, "time_step_s": 0.1, "colours": {"red": {"home": 1, "total": 1}, "green": {"home": 1, "total": 1},
        "blue": {"home": 1, "total": 1}}, "deposits": [{"step": 10, "colour": "blue"}, {"step": 20, "colour": "red"},
        {"step": 30, "colour": "green"}], "util_at": [{"horizon_s": 1800, "util_final": 50.0}],
        "longest_without_deposit": {"s": 1.0, "flagged": false},
        "robots": [{"grasps": 2, "drops_outside_home": 1}, {"grasps": 1, "drops_outside_home": 0}]})";
    const TrialRecord r = read_trial(dir.string());
    EXPECT_EQ(r.out_of_order, 1);
    EXPECT_EQ(r.pucks_home, 3);
    EXPECT_DOUBLE_EQ(r.last_deposit_s, 3.0);
    EXPECT_EQ(r.params, "default");
    EXPECT_EQ(r.status(), "done");
    EXPECT_EQ(r.grasps, 3);
    EXPECT_EQ(r.drops_outside_home, 1);
    EXPECT_NE(trials_csv({r}).find("env1,timer,default,,,,1,5,4,done,50.0000,50.0000,1,1,1,3,3.0,1.0,0,1,3,1,100,10.0,0.500,"
                                   "inprocess,k,"),
              std::string::npos)
        << trials_csv({r});
    fs::remove_all(dir);
}

// Found by the fuzzers (tests/fuzz/corpus/fuzz_experiment_file/world-is-a-directory): a world
// path naming a folder threw from the file reader instead of an error naming it.
// A FIFO named as a world or parameter file is named as such, not as missing.
TEST(ExperimentFile, AWorldThatIsAFolderOrAFifoIsAnErrorNamingIt) {
    EXPECT_NE(error_of("name: x\nworlds: [.]\nalgorithms: [timer]\n").find("is not a regular file"), std::string::npos)
        << error_of("name: x\nworlds: [.]\nalgorithms: [timer]\n");
    const std::string fifo = (fs::temp_directory_path() / ("troupe-fifo-" + std::to_string(::getpid()))).string();
    fs::remove(fifo);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string world = "name: x\nworlds: [" + fifo + "]\nalgorithms: [timer]\n";
    EXPECT_NE(error_of(world).find("the world file " + fifo + " is not a regular file"), std::string::npos) << error_of(world);
    const std::string params = "name: x\nworlds: [" + std::string(TROUPE_SOURCE_DIR) + "/worlds/env1.yaml]\n"
                               "algorithms: [timer]\nparams: [" + fifo + "]\n";
    EXPECT_NE(error_of(params).find("the parameter file " + fifo + " is not a regular file"), std::string::npos) << error_of(params);
    fs::remove(fifo);
}

// Found by fuzz_experiment_file: a world path longer than the system allows made
// std::filesystem throw out of the loader instead of a clear error.
TEST(ExperimentFile, AWorldPathTooLongForTheSystemIsAMissingWorld) {
    const std::string world(5000, 'w');
    const std::string text = "name: x\nworlds: [" + world + "]\nalgorithms: [timer]\n";
    EXPECT_NE(error_of(text).find("no such world file"), std::string::npos) << error_of(text);
    const std::string params = "name: x\nworlds: [" + std::string(TROUPE_SOURCE_DIR) + "/worlds/env1.yaml]\n"
                               "algorithms: [timer]\nparams: [" + std::string(5000, 'p') + "]\n";
    EXPECT_NE(error_of(params).find("no such parameter file"), std::string::npos) << error_of(params);
}

TEST(Launcher, PutsTheHostAndTheQuotedCommandIntoTheTemplate) {
    using troupe::run::launch_command;
    EXPECT_EQ(launch_command("ssh {host} {command}", "node7", {"/opt/troupe/bin/troupe-robot", "--robot", "robot0"}),
              "ssh node7 '/opt/troupe/bin/troupe-robot' '--robot' 'robot0'");
    EXPECT_EQ(launch_command("srun -w {host} {command}", "n1", {"a b", "it's"}), "srun -w n1 'a b' 'it'\\''s'");
    EXPECT_EQ(launch_command("{command} # on {host} and {host}", "h", {"x"}), "'x' # on h and h");
}

TEST(Launcher, ATemplateNeedsItsCommandAndHostsWhenItNamesOne) {
    using troupe::run::check_launcher;
    EXPECT_EQ(check_launcher("", {}), "");
    EXPECT_EQ(check_launcher("ssh {host} {command}", {"a", "b"}), "");
    EXPECT_EQ(check_launcher("nice {command}", {}), "");
    EXPECT_NE(check_launcher("ssh {host}", {"a"}), "") << "no {command}";
    EXPECT_NE(check_launcher("ssh {host} {command}", {}), "") << "{host} without hosts";
    EXPECT_NE(check_launcher("", {"a"}), "") << "hosts without a launcher";
}

TEST(ScoreWorker, AnswersEachLineInOrderAndABadLineWithItsError) {
    const std::string world = kWorlds + "/env1.yaml";
    std::istringstream in(
        "{\"id\": 1, \"world\": \"" + world + "\", \"algorithm\": \"timer\", \"seed\": 3, \"time_limit_s\": 30}\n"
        "not json\n"
        "\n"
        "{\"id\": \"b\", \"world\": \"" + world + "\", \"algorithm\": \"timer\", \"seed\": 3, \"time_limit_s\": 30, "
        "\"set\": {\"random_walk.forward_mps\": 0.2}, \"horizons_s\": [10]}\n"
        "{\"id\": 3, \"world\": \"" + world + "\", \"algorithm\": \"timer\", \"seed\": 3, \"set\": {\"robot.max_speed_mps\": 50}}\n"
        "{\"id\": 4, \"world\": \"" + world + "\", \"algorithm\": \"greedy\", \"seed\": 3}\n"
        "{\"id\": 5, \"world\": \"" + world + "\", \"algorithm\": \"timer\", \"seed\": 3, \"colour\": 1}\n");
    std::ostringstream out;
    EXPECT_EQ(serve_scores(in, out), 4);
    std::istringstream lines(out.str());
    std::vector<nlohmann::json> answers;
    for (std::string line; std::getline(lines, line);) answers.push_back(nlohmann::json::parse(line));
    ASSERT_EQ(answers.size(), 6u) << out.str();  // the blank line is skipped
    EXPECT_EQ(answers[0]["id"], 1);
    EXPECT_EQ(answers[0]["status"], "truncated");
    EXPECT_EQ(answers[0]["steps"], 300);
    EXPECT_TRUE(answers[1].contains("error"));
    EXPECT_EQ(answers[2]["id"], "b");
    EXPECT_NE(answers[2]["state_hash"], answers[0]["state_hash"]) << "the reading changed the trial";
    EXPECT_TRUE(answers[2]["util_at"].contains("10"));
    EXPECT_NE(answers[3]["error"].get<std::string>().find("robot.max_speed_mps: must be from 0.01 to 10"), std::string::npos);
    EXPECT_TRUE(answers[4].contains("error"));
    EXPECT_NE(answers[5]["error"].get<std::string>().find("unknown field 'colour'"), std::string::npos);
}

TEST(ScoreWorker, ATrialScoredInProcessIsTheTrialTheRunnerRuns) {
    // The same seed, reading and layout through troupe-run trial's path (files) and the worker's (text).
    const fs::path dir = fs::temp_directory_path() / ("troupe-score-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    TrialSpec spec;
    spec.world = kWorlds + "/env1.yaml";
    spec.world_name = "env1";
    spec.algorithm = "probabilistic";
    spec.seed = 11;
    spec.time_limit_s = 60;
    spec.settings = {{"probabilistic.p_drop.blue", 0.3}, {"gripper.lift_time_s", 0.5}};
    spec.layout = 2;
    spec.key = "k";
    ASSERT_TRUE(run_trial(spec, dir.string(), {"inprocess"}, std::atomic<bool>{false}).ok);
    std::ifstream in(dir / "results.json");
    const nlohmann::json results = nlohmann::json::parse(in);
    const nlohmann::json answer = score_trial({{"world", spec.world}, {"algorithm", "probabilistic"}, {"seed", 11}, {"time_limit_s", 60},
                                               {"set", {{"probabilistic.p_drop.blue", 0.3}, {"gripper.lift_time_s", 0.5}}}, {"layout", 2}});
    EXPECT_EQ(answer["state_hash"], results["state_hash"]);
    EXPECT_EQ(answer["util_final"], results["util_final"]);
    fs::remove_all(dir);
}

TEST(ScoreWorker, TheKeyTablesListEveryWorldAndParameterKey) {
    const nlohmann::json keys = key_tables()["keys"];
    int world = 0, params = 0;
    for (const auto& k : keys) (k["kind"] == "world" ? world : params) += 1;
    EXPECT_EQ(world, static_cast<int>(troupe::world_number_keys().size()));
    EXPECT_EQ(params, static_cast<int>(troupe::client::param_keys().size()));
    bool found = false;
    for (const auto& k : keys)
        if (k["key"] == "timer.alarm_steps.green") {
            found = true;
            EXPECT_EQ(k["default"], 750);
            EXPECT_TRUE(k["integer"].get<bool>());
        }
    EXPECT_TRUE(found);
}

// The axes multiply: a file of a few lines could ask for more trials than memory holds.
TEST(ExperimentFile, AMatrixOfMoreThanAMillionTrialsIsRefusedBeforeItIsExpanded) {
    EXPECT_EQ(error_of("name: t\nworlds: [env1.yaml, env2.yaml]\nalgorithms: [standard, timer]\ntrials: 250000\n"), "");
    const std::string msg = error_of("name: t\nworlds: [env1.yaml, env2.yaml]\nalgorithms: [standard, timer]\ntrials: 250001\n");
    EXPECT_NE(msg.find("250001 trials x 2 worlds x 2 algorithms make more than 1000000 trials"), std::string::npos) << msg;
    std::string layouts = "layouts: [own";
    for (int i = 1; i < 2000; ++i) layouts += ", " + std::to_string(i);
    const std::string big = error_of("name: t\nworlds: [env1.yaml]\nalgorithms: [standard]\ntrials: 1000\nrobots: [1, 2, 3, 4]\n" + layouts + "]\n");
    EXPECT_NE(big.find("1000 trials x 4 team sizes x 2000 layouts make more than 1000000 trials"), std::string::npos) << big;
}

TEST(ExperimentFile, AKeyGivenAsNullIsAnErrorNotItsDefault) {
    EXPECT_NE(error_of(experiment_text("[standard]", "robots: ~\n")).find("robots: has no value (null)"), std::string::npos)
        << error_of(experiment_text("[standard]", "robots: ~\n"));
    EXPECT_NE(error_of("name: t\nworlds: [env1.yaml]\nalgorithms: [standard]\ntrials: ~\n").find("trials: has no value (null)"),
              std::string::npos);
    EXPECT_NE(error_of(experiment_text("[standard]", "time_limit_s:\n")).find("time_limit_s: has no value (null)"), std::string::npos);
    EXPECT_NE(error_of(experiment_text("[standard]", "events: ~\n")).find("events: has no value (null)"), std::string::npos);
    EXPECT_NE(error_of(experiment_text("[standard]", "readings: [{name: a, set: ~}]\n")).find("readings[0].set: has no value (null)"),
              std::string::npos);
    EXPECT_NE(error_of(experiment_text("[standard]", "readings: [{name: a, set: {random_walk.forward_mps: ~}}]\n"))
                  .find("readings[0].set.random_walk.forward_mps: has no value (null)"),
              std::string::npos);
}

TEST(ExperimentFile, NamesThatGoIntoFolderNamesHaveBoundedLengths) {
    EXPECT_EQ(error_of("name: " + std::string(64, 'n') + "\nworlds: [env1.yaml]\nalgorithms: [standard]\n"), "");
    EXPECT_NE(error_of("name: " + std::string(65, 'n') + "\nworlds: [env1.yaml]\nalgorithms: [standard]\n")
                  .find("name: is 65 characters; at most 64 are taken"),
              std::string::npos);
    EXPECT_NE(error_of(experiment_text("[standard]", "readings: [{name: " + std::string(65, 'r') + "}]\n"))
                  .find("readings[0].name: is 65 characters"),
              std::string::npos);
}

// An experiment file that is not a regular file: a FIFO blocked for ever.
TEST(ExperimentFile, AFifoOrADeviceIsAClearErrorAtOnce) {
    troupe::test::expect_special_files_refused<ExperimentFileError>("experiment file",
                                                                    [](const std::string& path) { load_experiment_file(path); });
}
