// The re-simulation recording (common/resim_format.hpp) as a user would check
// it: an env1 trial recorded as its inputs replays as its LCM log does, seek
// for seek and click for click, exports to the very same LCM log, in a
// hundredth of a compact recording's bytes; a trial ended from outside
// replays to the same end; and a recording the build cannot replay as
// recorded (changed inputs, a damaged header) is an error naming the step or
// the field, never a different trial shown as if it were the one recorded.
#include "channels.hpp"
#include "compact_log.hpp"
#include "inprocess_trial.hpp"
#include "log_index.hpp"
#include "recorded_trial.hpp"
#include "resim_playback.hpp"
#include "resim_recording.hpp"
#include "trial_recorder.hpp"
#include "world_loader.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
namespace view = troupe::view;
using troupe::test::recorded_env1_trial;
using troupe::test::results_of;
using troupe::test::seen_at;

namespace {

std::string bytes_of(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<troupe::compact_log::Event> events_of(const std::string& path) {
    std::vector<troupe::compact_log::Event> all, block;
    std::FILE* f = std::fopen(path.c_str(), "rb");
    EXPECT_NE(f, nullptr);
    troupe::compact_log::Reader reader(f, path);
    troupe::compact_log::BlockHead head;
    std::vector<long long> blocks;
    while (reader.next_head(head)) blocks.push_back(head.offset);
    for (long long b : blocks) {
        reader.read_block(b, block);
        all.insert(all.end(), block.begin(), block.end());
    }
    std::fclose(f);
    return all;
}

// The events written again as a recording at path, each through edit (given the event and, for a
// step's inputs, its step; else -1), which may change its data.
void rewrite(const std::vector<troupe::compact_log::Event>& events, const std::string& path,
             const std::function<void(troupe::compact_log::Event&, std::int64_t)>& edit) {
    troupe::compact_log::Writer w(path);
    std::int64_t step = 0;
    for (troupe::compact_log::Event e : events) {
        troupe::compact_log::EventHint hint;
        if (e.channel == troupe::Channels().resim_step()) {
            hint.snapshot = true;
            hint.step = step++;
        }
        edit(e, hint.snapshot ? hint.step : -1);
        w.write(e.channel, e.data.data(), e.data.size(), e.timestamp_us, hint);
    }
}

// The header's JSON, changed by change.
void edit_header(troupe::compact_log::Event& e, const std::function<void(nlohmann::json&)>& change) {
    if (e.channel != troupe::Channels().resim_header()) return;
    nlohmann::json h = nlohmann::json::parse(e.data.begin(), e.data.end());
    change(h);
    const std::string text = h.dump();
    e.data.assign(text.begin(), text.end());
}

std::string replay_error(const std::string& path, std::int64_t seek_to) {
    try {
        view::LogIndex log(path, "TROUPE", nullptr, troupe::resimulator());
        view::Scene scene("TROUPE");
        log.load(log.at_or_before(seek_to), scene);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(ResimRecording, AnEnv1TrialReplaysAndExportsAsItsLcmLogBitForBitInUnder60BytesAStep) {
    const fs::path plain = recorded_env1_trial("lcmlog"), resim = recorded_env1_trial("resim");
    const nlohmann::json rp = results_of(plain), rr = results_of(resim);
    EXPECT_EQ(rp["state_hash"], rr["state_hash"]);
    const double steps = rr["steps"].get<double>();
    const double bytes_per_step = static_cast<double>(fs::file_size(resim / "trial.trec")) / steps;
    EXPECT_LE(bytes_per_step, 60.0);

    view::LogIndex a((plain / "trial.lcmlog").string(), "TROUPE");
    view::LogIndex b((resim / "trial.trec").string(), "TROUPE", nullptr, troupe::resimulator());
    EXPECT_TRUE(b.resimulated());
    // Every step, in order, then seeks back and forth.
    troupe::test::expect_replays_alike(a, b, {a.snapshots().size() - 1, 0, a.snapshots().size() / 2, 129, 128, 1, a.snapshots().size() - 2});
    if (HasFatalFailure()) return;

    // Exported, it is the LCM log the other format wrote, byte for byte.
    const fs::path exported = resim / "exported.lcmlog";
    b.export_lcmlog(exported.string());
    EXPECT_EQ(bytes_of(exported), bytes_of(plain / "trial.lcmlog"));
    // Without a re-simulator (a reader of the wire alone), it is a clear refusal.
    try {
        view::LogIndex c((resim / "trial.trec").string(), "TROUPE");
        ADD_FAILURE() << "indexed without a re-simulator";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("re-simulation recording"), std::string::npos) << e.what();
    }
    fs::remove_all(plain);
    fs::remove_all(resim);
}

namespace {

// Both recordings of one env2 trial at once (Probabilistic, seed 11), ended by a signal at step end_at;
// checks that the re-simulation recording replays and exports as the LCM log.
void check_ended_from_outside_at(std::int64_t end_at) {
    SCOPED_TRACE("ended at step " + std::to_string(end_at));
    const fs::path dir = fs::temp_directory_path() / ("troupe-resim-end-" + std::to_string(::getpid()) + "-" + std::to_string(end_at));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string world_file = TROUPE_SOURCE_DIR "/worlds/env2.yaml";
    const troupe::WorldDef world = troupe::load_world_file(world_file);
    {
        troupe::InProcessTrial trial(world, "probabilistic", 11);
        troupe::TrialRecorder plain((dir / "trial.lcmlog").string(), "TROUPE", 5, troupe::FeedSchedule{50, 0, 0.0});
        troupe::ResimHeader h;
        h.build = troupe::resim_build_name();
        h.trial_id = 5;
        h.world_file = world_file;
        h.world_text = bytes_of(world_file);
        h.world_digest = troupe::ResimHeader::digest_of(world);
        h.seed = 11;
        h.algorithm = "probabilistic";
        h.feed = troupe::FeedSchedule{50, 0, 0.0};
        h.robots = static_cast<int>(world.robots.size());
        troupe::ResimRecorder resim((dir / "trial.trec").string(), h);
        trial.record(plain);
        resim.watch(trial.trial());
        trial.run(end_at);
        trial.trial().end(troupe::TrialEnd::Interrupted);
    }
    if (end_at == 0) {
        // Never started, it showed nothing (no GEOMETRY): both recordings say so alike.
        auto refusal = [](const std::string& path, const troupe::resim::Resimulator& r) -> std::string {
            try {
                view::LogIndex log(path, "TROUPE", nullptr, r);
            } catch (const std::exception& e) {
                return e.what();
            }
            return "";
        };
        EXPECT_NE(refusal((dir / "trial.lcmlog").string(), {}).find("no TROUPE/GEOMETRY"), std::string::npos);
        const std::string why = refusal((dir / "trial.trec").string(), troupe::resimulator());
        EXPECT_NE(why.find("no TROUPE/GEOMETRY"), std::string::npos) << why;
        EXPECT_EQ(why.find("diverged"), std::string::npos) << why;
        fs::remove_all(dir);
        return;
    }
    view::LogIndex a((dir / "trial.lcmlog").string(), "TROUPE");
    view::LogIndex b((dir / "trial.trec").string(), "TROUPE", nullptr, troupe::resimulator());
    ASSERT_EQ(b.last_step(), end_at);
    ASSERT_EQ(a.snapshots().size(), b.snapshots().size());
    for (std::size_t i : {b.snapshots().size() - 1, std::size_t{0}, b.snapshots().size() / 2, b.snapshots().size() - 1})
        ASSERT_EQ(seen_at(a, i, 4), seen_at(b, i, 4)) << "snapshot " << i;
    b.export_lcmlog((dir / "exported.lcmlog").string());
    EXPECT_EQ(bytes_of(dir / "exported.lcmlog"), bytes_of(dir / "trial.lcmlog"));
    fs::remove_all(dir);
}

}  // namespace

TEST(ResimRecording, ATrialEndedFromOutsideReplaysToTheSameEndAlsoBeforeItsFirstStep) {
    check_ended_from_outside_at(1234);
    check_ended_from_outside_at(0);  // stopped before it began (a runner told to stop at once)
}

namespace {

// An env2 trial (Probabilistic, seed 11) recorded for re-simulation, changed from outside by
// change once at steps have been taken (a supervisor's SET_POSE or EVENT does the same to the
// Trial), run to step 600 and ended from outside.
std::string recorded_changed_from_outside(const std::string& name, const std::function<void(troupe::Trial&)>& change,
                                          std::int64_t at = 300) {
    const fs::path dir = fs::temp_directory_path() / ("troupe-resim-outside-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string world_file = TROUPE_SOURCE_DIR "/worlds/env2.yaml";
    const troupe::WorldDef world = troupe::load_world_file(world_file);
    troupe::InProcessTrial trial(world, "probabilistic", 11);
    troupe::ResimHeader h = troupe::ResimHeader::of_trial(world, world_file, 11, "probabilistic", "");
    h.trial_id = 5;
    troupe::ResimRecorder resim((dir / "trial.trec").string(), h);
    resim.watch(trial.trial());
    trial.run(at);
    change(trial.trial());
    trial.run(600);
    trial.trial().end(troupe::TrialEnd::Interrupted);
    return (dir / "trial.trec").string();
}

}  // namespace

TEST(ResimRecording, ATrialChangedFromOutsideReplaysUpToTheChangeAndThenSaysWhatChangedIt) {
    const troupe::Pose2 pose{4.0, 2.0, 1.5};
    const std::string moved_robot = recorded_changed_from_outside("robot", [&](troupe::Trial& t) { ASSERT_TRUE(t.move_robot(1, pose)); });
    const std::string moved_puck = recorded_changed_from_outside("puck", [&](troupe::Trial& t) { ASSERT_TRUE(t.move_puck(3, pose)); });
    const std::string failed = recorded_changed_from_outside("event", [](troupe::Trial& t) {
        troupe::WorldEvent e;
        e.kind = troupe::EventKind::RobotFail;
        e.robot = "robot2";
        t.schedule(e);
    });
    const std::string refused = recorded_changed_from_outside("refused", [&](troupe::Trial& t) {
        ASSERT_FALSE(t.move_robot(1, troupe::Pose2{-5.0, 2.0, 0.0})) << "outside the arena";
        ASSERT_FALSE(t.move_puck(100000, pose));
    });
    for (const std::string& trec : {moved_robot, moved_puck, failed}) {
        SCOPED_TRACE(trec);
        EXPECT_EQ(replay_error(trec, 299), "");
        const std::string why = replay_error(trec, 300);
        EXPECT_NE(why.find("trial.trec: the recorded trial was changed from outside during step 300 ("), std::string::npos) << why;
        EXPECT_NE(why.find("), which a re-simulation cannot do again: it replays up to step 299"), std::string::npos) << why;
    }
    EXPECT_NE(replay_error(moved_robot, 300).find("(robot1 moved from outside to x 4 m, y 2 m, yaw 1.5 rad)"), std::string::npos);
    EXPECT_NE(replay_error(moved_puck, 300).find("(puck:3 moved from outside to x 4 m"), std::string::npos);
    EXPECT_NE(replay_error(failed, 300).find("(a robot_fail world event from outside)"), std::string::npos) << replay_error(failed, 300);
    // A move refused changed nothing, and is not kept: the trial replays to its end.
    EXPECT_EQ(replay_error(refused, 600), "");
    // Before the first step (a supervisor's message while the server waits for its robots), and
    // during the last, which an end from outside cut short.
    auto move = [&](troupe::Trial& t) { ASSERT_TRUE(t.move_robot(1, pose)); };
    const std::string first = recorded_changed_from_outside("first", move, 0), last = recorded_changed_from_outside("last", move, 600);
    EXPECT_NE(replay_error(first, 0).find("changed from outside before its first step (robot1 moved"), std::string::npos) << replay_error(first, 0);
    EXPECT_NE(replay_error(first, 0).find("none of its steps replays"), std::string::npos) << replay_error(first, 0);
    EXPECT_EQ(replay_error(last, 599), "");
    EXPECT_NE(replay_error(last, 600).find("changed from outside during step 600 (robot1 moved"), std::string::npos) << replay_error(last, 600);
    EXPECT_NE(replay_error(last, 600).find("it replays up to step 599"), std::string::npos) << replay_error(last, 600);
    for (const std::string& trec : {moved_robot, moved_puck, failed, refused, first, last}) fs::remove_all(fs::path(trec).parent_path());
}

TEST(ResimRecording, AFloorPlanImageChangedSinceTheRecordingIsAClearErrorNotAnotherTrial) {
    const fs::path dir = fs::temp_directory_path() / ("troupe-resim-plan-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "plan.pbm") << "P1\n8 8\n11111111\n10000001\n10000001\n10011001\n10011001\n10000001\n10000001\n11111111\n";
    std::ofstream(dir / "w.yaml") << "floor_plan: {image: plan.pbm, size_m: [8, 8]}\nhome: {x_min_m: 1, x_max_m: 2, y_min_m: 1, y_max_m: 2}\n";
    troupe::run::TrialSpec spec;
    spec.world = (dir / "w.yaml").string();
    spec.world_name = "w";
    spec.algorithm = "timer";
    spec.seed = 1;
    spec.time_limit_s = 5;
    spec.key = "k";
    troupe::run::RunOptions opt{"inprocess"};
    opt.record = true;
    opt.record_format = "resim";
    ASSERT_TRUE(troupe::run::run_trial(spec, (dir / "out").string(), opt, std::atomic<bool>{false}).ok);
    const std::string trec = (dir / "out" / "trial.trec").string();
    EXPECT_EQ(replay_error(trec, 50), "");
    // The inner block moved: the world file's text is the recorded one, its image is not.
    std::ofstream(dir / "plan.pbm") << "P1\n8 8\n11111111\n10000001\n10000001\n11000001\n11000001\n10000001\n10000001\n11111111\n";
    EXPECT_NE(replay_error(trec, 0).find("is not the one recorded (a file it reads, such as a floor plan's image, has changed)"),
              std::string::npos)
        << replay_error(trec, 0);
    fs::remove_all(dir);
}

TEST(ResimRecording, ChangedInputsOrADamagedHeaderAreAClearErrorNamingWhere) {
    const fs::path dir = recorded_env1_trial("resim", 100);
    const std::vector<troupe::compact_log::Event> events = events_of((dir / "trial.trec").string());
    ASSERT_GT(events.size(), 900u);
    ASSERT_EQ(events[0].channel, "TROUPE/RESIM");

    // One robot's recorded command at step 500 changed by a bit: a seek past it says so, with both.
    const std::string changed = (dir / "changed.trec").string();
    rewrite(events, changed, [](troupe::compact_log::Event& e, std::int64_t step) {
        if (step != 500) return;
        ASSERT_EQ(e.data.at(0), 1);  // a command: kind, robot, forward (8 bytes) ...
        e.data.at(3) ^= 1;
    });
    // Step 499 is shown with the commands given during it, which step 500's inputs hold.
    EXPECT_EQ(replay_error(changed, 498), "");
    const std::string why = replay_error(changed, 499);
    EXPECT_NE(why.find("diverged from the recording at step 500"), std::string::npos) << why;
    EXPECT_NE(why.find("recorded robot 0 command forward 0.29999999999998"), std::string::npos) << why;
    EXPECT_NE(why.find("re-simulated robot 0 command forward 0.29999999999999999"), std::string::npos) << why;
    EXPECT_NE(why.find("changed.trec"), std::string::npos) << why;

    // Another seed in the header: env1's layout is the seed's alone, so the first difference is in the
    // robots' first random turns.
    const std::string reseeded = (dir / "reseeded.trec").string();
    rewrite(events, reseeded, [](troupe::compact_log::Event& e, std::int64_t) { edit_header(e, [](nlohmann::json& h) { h["seed"] = 8; }); });
    const std::string seeded_why = replay_error(reseeded, 0);
    EXPECT_NE(seeded_why.find("at step 1 (in the inputs given during step 0"), std::string::npos) << seeded_why;
    EXPECT_NE(seeded_why.find("recorded robot 0 command"), std::string::npos) << seeded_why;

    // A header that is not JSON, or that names an algorithm this build does not have.
    const std::string damaged = (dir / "damaged.trec").string(), unknown = (dir / "unknown.trec").string();
    rewrite(events, damaged, [](troupe::compact_log::Event& e, std::int64_t) {
        if (e.channel == "TROUPE/RESIM") e.data.resize(e.data.size() / 2);
    });
    rewrite(events, unknown, [](troupe::compact_log::Event& e, std::int64_t) {
        edit_header(e, [](nlohmann::json& h) { h["algorithm"] = "no_such_algorithm"; });
    });
    EXPECT_NE(replay_error(damaged, 0).find("re-simulation header is damaged"), std::string::npos) << replay_error(damaged, 0);
    EXPECT_NE(replay_error(unknown, 0).find("no_such_algorithm"), std::string::npos) << replay_error(unknown, 0);
    // Numbers out of range are named, not cast.
    const std::string huge = (dir / "huge.trec").string(), negative = (dir / "negative.trec").string();
    rewrite(events, huge, [](troupe::compact_log::Event& e, std::int64_t) { edit_header(e, [](nlohmann::json& h) { h["robots"] = 1e30; }); });
    rewrite(events, negative, [](troupe::compact_log::Event& e, std::int64_t) { edit_header(e, [](nlohmann::json& h) { h["seed"] = -1; }); });
    EXPECT_NE(replay_error(huge, 0).find("header's robots is not an integer from 0"), std::string::npos) << replay_error(huge, 0);
    EXPECT_NE(replay_error(negative, 0).find("header's seed is not an unsigned"), std::string::npos) << replay_error(negative, 0);
    const std::string endless = (dir / "endless.trec").string();
    rewrite(events, endless, [](troupe::compact_log::Event& e, std::int64_t) { edit_header(e, [](nlohmann::json& h) { h["time_limit_s"] = 1e300; }); });
    EXPECT_NE(replay_error(endless, 0).find("header's time_limit_s is not 0 or a number of seconds from 0.1 to 1e7"), std::string::npos)
        << replay_error(endless, 0);
    fs::remove_all(dir);
}

TEST(ResimRecording, ALongTrialIsIndexedFromItsTablesAndSeeksToItsEndByReSimulating) {
    // env3 Probabilistic, seed 2: 69,724 steps, over a minute and a half of simulated time per robot.
    const fs::path dir = fs::temp_directory_path() / ("troupe-resim-long-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    troupe::run::TrialSpec spec;
    spec.world = TROUPE_SOURCE_DIR "/worlds/env3.yaml";
    spec.world_name = "env3";
    spec.algorithm = "probabilistic";
    spec.seed = 2;
    spec.key = "k";
    troupe::run::RunOptions opt{"inprocess"};
    opt.record = true;
    opt.record_format = "resim";
    ASSERT_TRUE(troupe::run::run_trial(spec, dir.string(), opt, std::atomic<bool>{false}).ok);
    const nlohmann::json r = results_of(dir);
    const auto steps = r["steps"].get<std::int64_t>();
    ASSERT_GE(steps, 60000);

    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    view::LogIndex log((dir / "trial.trec").string(), "TROUPE", nullptr, troupe::resimulator());
    const auto t1 = Clock::now();
    view::Scene scene("TROUPE");
    log.load(log.snapshots().size() - 1, scene);  // a seek to the end: every step re-simulated and checked
    const auto t2 = Clock::now();
    EXPECT_EQ(log.last_step(), steps);
    EXPECT_EQ(scene.frame_json({-1, false}, false)["state_hash"].get<std::string>(),
              std::to_string(std::stoull(r["state_hash"].get<std::string>(), nullptr, 16)));
    std::printf("indexed %lld steps in %.3f s; sought to the end in %.3f s; %.1f bytes a step\n", static_cast<long long>(steps),
                std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(),
                static_cast<double>(fs::file_size(dir / "trial.trec")) / static_cast<double>(steps));
    fs::remove_all(dir);
}
