// The observers' schedule (server/io/trial_feed.hpp), as the server and the
// in-process recorder both keep it: GEOMETRY at the opening and every 1000
// steps, periodic STATUS at multiples of status_every after step 0, a WORLD of
// every step in a recording, published ones at multiples of snapshot_every,
// the final step's schedule and the end announced.
#include "test_worlds.hpp"
#include "trial.hpp"
#include "trial_feed.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

using namespace troupe;

namespace {

struct Sent {
    std::string channel;
    std::int64_t step;
    int state = -1;          // STATUS: its state
    bool published = true;   // WORLD: false when only recorded
};

// Keeps what the feed sends; its driver has links for the first `linked` robots, all attached.
struct ListOutlet final : TrialFeed::Outlet {
    std::vector<Sent> sent;
    std::size_t linked = 1000;
    std::vector<std::size_t> attached_sizes;
    std::vector<std::int8_t> last_robot_status;  // of the last WORLD published
    void publish(const std::string& c, const troupe_lcm::world_geometry_t& m) override { sent.push_back({c, m.header.step}); }
    void publish(const std::string& c, const troupe_lcm::trial_status_t& m) override { sent.push_back({c, m.header.step, m.state}); }
    void publish(const std::string& c, const troupe_lcm::world_snapshot_t& m) override {
        sent.push_back({c, m.header.step});
        last_robot_status = m.robot_status;
    }
    bool records() const override { return true; }
    void record(const std::string& c, const troupe_lcm::world_snapshot_t& m) override { sent.push_back({c, m.header.step, -1, false}); }
    TrialFeed::DriverFacts facts() const override { return {}; }
    void mark_attached(std::vector<std::uint8_t>& attached) const override {
        const_cast<ListOutlet*>(this)->attached_sizes.push_back(attached.size());
        for (std::size_t i = 0; i < attached.size() && i < linked; ++i) attached[i] = 1;
    }
    std::vector<std::int64_t> steps_of(const std::string& channel, int state = -2) const {
        std::vector<std::int64_t> out;
        for (const Sent& s : sent)
            if (s.channel == channel && (state == -2 || s.state == state)) out.push_back(s.step);
        return out;
    }
};

WorldDef one_robot(double limit_s) {
    WorldDef w = test::bare_world();
    test::add_robot(w, "r0", 5, 5, 0);
    w.time_limit_s = limit_s;
    return w;
}

std::vector<std::int64_t> every(std::int64_t from, std::int64_t to, std::int64_t by) {
    std::vector<std::int64_t> out;
    for (std::int64_t k = from; k <= to; k += by) out.push_back(k);
    return out;
}

}  // namespace

TEST(TrialFeed, AnInProcessRecordingKeepsTheScheduleAndAnnouncesItsEndOnce) {
    Trial trial(one_robot(210.0), 1);  // 2100 steps to its time limit
    ListOutlet out;
    TrialFeed feed(out, "P", 7, FeedSchedule{50, 0, 0.0}, true);
    trial.add_hook(feed);
    trial.start();
    while (!trial.finished()) trial.step();
    ASSERT_EQ(trial.step_index(), 2100);
    EXPECT_EQ(out.steps_of("P/GEOMETRY"), (std::vector<std::int64_t>{0, 1000, 2000}));
    EXPECT_EQ(out.steps_of("P/STATUS", troupe_lcm::trial_status_t::RUNNING), every(50, 2100, 50));
    EXPECT_EQ(out.steps_of("P/STATUS", troupe_lcm::trial_status_t::FINISHED), (std::vector<std::int64_t>{2100}));
    EXPECT_EQ(out.steps_of("P/WORLD"), every(0, 2100, 1)) << "one WORLD of every step, none twice";
    EXPECT_EQ(out.sent.back().channel, "P/STATUS");
}

TEST(TrialFeed, TheServersFeedOpensBeforeTheStartAndItsDriverAnnouncesTheEnd) {
    Trial trial(one_robot(100.0), 1);
    ListOutlet out;
    TrialFeed feed(out, "P", 7, FeedSchedule{10, 25, 0.0}, false);
    trial.add_hook(feed);
    feed.open(trial);  // before the wait for robots
    trial.start();
    for (int k = 0; k < 60; ++k) trial.step();
    trial.end(TrialEnd::Supervisor);  // from outside, mid-trial: step 60 has had its schedule
    EXPECT_TRUE(out.steps_of("P/STATUS", troupe_lcm::trial_status_t::FINISHED).empty()) << "the driver says the end";
    for (int k = 0; k < 3; ++k) feed.announce_end(trial);
    EXPECT_EQ(out.steps_of("P/GEOMETRY"), (std::vector<std::int64_t>{0})) << "the opening's, not again at step 0";
    EXPECT_EQ(out.steps_of("P/STATUS", troupe_lcm::trial_status_t::RUNNING), every(10, 60, 10));
    EXPECT_EQ(out.steps_of("P/STATUS", troupe_lcm::trial_status_t::FINISHED), (std::vector<std::int64_t>{60, 60, 60}));
    std::vector<std::int64_t> published;
    for (const Sent& s : out.sent)
        if (s.channel == "P/WORLD" && s.published) published.push_back(s.step);
    EXPECT_EQ(published, (std::vector<std::int64_t>{0, 25, 50, 60, 60, 60}));
    EXPECT_EQ(out.steps_of("P/WORLD").size(), 61u + 3u) << "one of each step 0..60, and the end's three";
}

TEST(TrialFeed, ARobotThatJoinedWithoutALinkYetIsShownDetached) {
    WorldDef w = one_robot(100.0);
    WorldEvent join;
    join.step = 3;
    join.kind = EventKind::RobotJoin;
    join.robot = "r1";
    join.placement = Placement::Pose;
    join.pose = {3.0, 3.0, 0.0};
    w.events.push_back(join);
    Trial trial(w, 1);
    ListOutlet out;
    out.linked = 1;  // the driver knows r0 only, as the server before it acts on the join
    TrialFeed feed(out, "P", 7, FeedSchedule{10, 1, 0.0}, false);
    trial.add_hook(feed);
    trial.start();
    for (int k = 0; k < 3; ++k) trial.step();
    ASSERT_EQ(trial.sim().robot_count(), 2);
    ASSERT_FALSE(out.attached_sizes.empty());
    EXPECT_EQ(out.attached_sizes.back(), 2u) << "one flag per robot of the simulation, the joined one included";
    EXPECT_EQ(out.last_robot_status, (std::vector<std::int8_t>{troupe_lcm::world_snapshot_t::ROBOT_ATTACHED,
                                                               troupe_lcm::world_snapshot_t::ROBOT_DETACHED}));
}
