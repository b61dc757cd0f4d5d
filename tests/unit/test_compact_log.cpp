// The compact recording (common/compact_log.hpp) as a user would check it: an
// env1 trial recorded both ways replays alike, seek for seek and click for
// click (the same page frames, readings and inspected state at every step), in
// a tenth of the bytes; and a damaged or cut-short recording is an error that
// names where, never a crash.
#include "compact_log.hpp"
#include "log_index.hpp"
#include "recorded_trial.hpp"
#include "scene.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace troupe::run;
namespace fs = std::filesystem;
namespace view = troupe::view;

namespace {

using troupe::test::recorded_env1_trial;

fs::path recorded(const std::string& format, double time_limit_s = 0) { return recorded_env1_trial(format, time_limit_s); }
nlohmann::json results(const fs::path& dir) { return troupe::test::results_of(dir); }
nlohmann::json seen(view::LogIndex& log, std::size_t i, int robots) { return troupe::test::seen_at(log, i, robots); }

std::string refusal(const std::string& path) {
    try {
        view::LogIndex log(path, "TROUPE");
        view::Scene scene("TROUPE");
        for (std::size_t i = 0; i < log.snapshots().size(); ++i) log.load(i, scene);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(CompactRecording, AnEnv1TrialTakesAtMost600BytesAStepAndReplaysAsTheLcmLogDoes) {
    const fs::path plain = recorded("lcmlog"), compact = recorded("compact");
    const nlohmann::json rp = results(plain), rc = results(compact);
    EXPECT_EQ(rp["state_hash"], rc["state_hash"]);
    const double steps = rc["steps"].get<double>();
    const double bytes_per_step = static_cast<double>(fs::file_size(compact / "trial.tlog")) / steps;
    EXPECT_LE(bytes_per_step, 600.0);
    EXPECT_LE(bytes_per_step * 8, static_cast<double>(fs::file_size(plain / "trial.lcmlog")) / steps);

    view::LogIndex a((plain / "trial.lcmlog").string(), "TROUPE"), b((compact / "trial.tlog").string(), "TROUPE");
    EXPECT_FALSE(a.compact());
    EXPECT_TRUE(b.compact());
    // Every step, in order, then seeks back and forth across blocks.
    troupe::test::expect_replays_alike(a, b, {a.snapshots().size() - 1, 0, a.snapshots().size() / 2, 129, 127});
    if (HasFatalFailure()) return;

    // Exported, it is an LCM log with the same events, and indexes as the original does.
    const std::string exported = (compact / "exported.lcmlog").string();
    b.export_lcmlog(exported);
    view::LogIndex c(exported, "TROUPE");
    EXPECT_FALSE(c.compact());
    ASSERT_EQ(c.snapshots().size(), a.snapshots().size());
    EXPECT_EQ(fs::file_size(exported), fs::file_size(plain / "trial.lcmlog"));
    for (std::size_t i : {std::size_t{0}, a.snapshots().size() / 3, a.snapshots().size() - 1}) EXPECT_EQ(seen(a, i, 4), seen(c, i, 4));
    fs::remove_all(plain);
    fs::remove_all(compact);
}

TEST(CompactRecording, ADamagedOrCutShortRecordingIsAClearErrorNeverACrash) {
    const fs::path dir = recorded("compact", 60);
    const std::string path = (dir / "trial.tlog").string();
    std::string bytes;
    {
        std::ifstream in(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    ASSERT_GT(bytes.size(), 1000u);
    auto variant = [&](const std::string& name, const std::string& content) {
        const std::string p = (dir / name).string();
        std::ofstream(p, std::ios::binary) << content;
        return p;
    };
    // A byte flipped anywhere in a block: its checksum or its head says so, with the block's offset.
    for (std::size_t at : {std::size_t{8}, std::size_t{20}, std::size_t{40}, bytes.size() / 2, bytes.size() - 5}) {
        std::string damaged = bytes;
        damaged[at] = static_cast<char>(damaged[at] ^ 0x5A);
        const std::string why = refusal(variant("damaged.tlog", damaged));
        EXPECT_NE(why.find("block at byte"), std::string::npos) << at << ": " << why;
        EXPECT_NE(why.find("damaged.tlog"), std::string::npos) << why;
    }
    // Cut short: what was written whole still replays; cut before any whole block, nothing to replay.
    EXPECT_EQ(refusal(variant("cut.tlog", bytes.substr(0, bytes.size() - 7))), "");
    EXPECT_NE(refusal(variant("head.tlog", bytes.substr(0, 30))).find("no TROUPE/WORLD snapshot"), std::string::npos);
    // The mark alone, then garbage.
    EXPECT_NE(refusal(variant("junk.tlog", bytes.substr(0, 8) + std::string(4096, '\x7f'))).find("not a block"), std::string::npos);
    fs::remove_all(dir);
}

TEST(CompactRecording, A60000StepRecordingIsIndexedWithinASecond) {
    // A trial's recorded events, written again and again as one 60,000-step recording: the index reads
    // the blocks' snapshot tables and skips their events.
    const fs::path dir = recorded("compact", 120);
    std::vector<troupe::compact_log::Event> events;
    {
        std::FILE* f = std::fopen((dir / "trial.tlog").string().c_str(), "rb");
        ASSERT_NE(f, nullptr);
        troupe::compact_log::Reader reader(f, "trial.tlog");
        troupe::compact_log::BlockHead head;
        std::vector<long long> blocks;
        while (reader.next_head(head)) blocks.push_back(head.offset);
        std::vector<troupe::compact_log::Event> block;
        for (long long b : blocks) {
            reader.read_block(b, block);
            events.insert(events.end(), block.begin(), block.end());
        }
        std::fclose(f);
    }
    const std::string long_log = (dir / "long.tlog").string();
    {
        troupe::compact_log::Writer w(long_log);
        std::int64_t step = 0;
        for (std::size_t k = 0; step < 60000; k = (k + 1) % events.size()) {
            troupe::compact_log::EventHint hint;
            if (events[k].channel == "TROUPE/WORLD") {
                hint.snapshot = true;
                hint.step = step;
                hint.sim_time_s = 0.1 * static_cast<double>(step++);
            } else if (const std::string& c = events[k].channel; c.size() > 12 && c.compare(c.size() - 5, 5, "/DATA") == 0) {
                // robot_data_t: fingerprint, header (two int64, the robot's name), sim_time_s, position2d, the scan's fixed fields.
                const int name = static_cast<int>(c.size() - 12);  // "TROUPE/" NAME "/DATA"
                hint.laser_offset = 8 + 16 + 4 + name + 1 + 8 + 49 + 20;
                hint.laser_count = 181;
            }
            w.write(events[k].channel, events[k].data.data(), events[k].data.size(), events[k].timestamp_us, hint);
        }
    }
    const auto start = std::chrono::steady_clock::now();
    view::LogIndex log(long_log, "TROUPE");
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(log.snapshots().size(), 60000u);
    EXPECT_EQ(log.last_step(), 59999);
    EXPECT_LT(s, 1.0);
    std::printf("indexed 60,000 steps in %.3f s\n", s);
    view::Scene scene("TROUPE");
    log.load(log.at_or_before(45678), scene);  // a seek far in
    EXPECT_TRUE(scene.has_snapshot());
    fs::remove_all(dir);
}
