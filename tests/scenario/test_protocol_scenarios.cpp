// The protocol as docs/PROTOCOL.md states it, checked from the wire: a robot
// written against the document alone (here, a few lines of raw LCM in the
// test) against a real troupe-server over real LCM.
#include "exit_status.hpp"
#include "message_auth.hpp"
#include "scenario.hpp"

#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/attach_reply_t.hpp>
#include <troupe_lcm/attach_request_t.hpp>
#include <troupe_lcm/detach_t.hpp>
#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/robot_data_t.hpp>
#include <troupe_lcm/supervisor_cmd_t.hpp>
#include <troupe_lcm/trial_status_t.hpp>
#include <troupe_lcm/world_geometry_t.hpp>

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

using nlohmann::json;
using troupe::test::Process;
using troupe::test::Scene;
using troupe::test::kBin;
using namespace std::chrono_literals;

namespace {

const std::string kTwoRobots =
    "name: protocol\ntime_limit_s: 3000\narena: {width_m: 6, height_m: 6}\n"
    "home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}\n"
    "pucks: {list: [{x_m: 4, y_m: 4, colour: red}]}\n"
    "robots:\n  - {name: robot0, x_m: 3, y_m: 3, heading_deg: 180}\n  - {name: robot1, x_m: 4, y_m: 1.5, heading_deg: 0}\n";

// A robot of a few lines, as a user would write one from docs/PROTOCOL.md: it hears
// everything for robot1 on the base URL and answers when told to.
struct RawRobot {
    lcm::LCM lcm;
    std::vector<troupe_lcm::attach_reply_t> replies;
    std::vector<troupe_lcm::robot_data_t> data;
    std::vector<troupe_lcm::detach_t> detaches;
    std::int64_t trial_id = 0;

    explicit RawRobot(const std::string& url) : lcm(url) {
        lcm.subscribe("TROUPE/ATTACH_REPLY", &RawRobot::on_reply, this);
        lcm.subscribe("TROUPE/robot1/DATA", &RawRobot::on_data, this)->setQueueCapacity(1000);
        lcm.subscribe("TROUPE/DETACH", &RawRobot::on_detach, this);
        lcm.subscribe("TROUPE/STATUS", &RawRobot::on_status, this);
    }
    void on_reply(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::attach_reply_t* m) {
        if (m->robot == "robot1") replies.push_back(*m);
    }
    void on_data(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::robot_data_t* m) { data.push_back(*m); }
    void on_detach(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::detach_t* m) {
        if (m->header.robot == "robot1") detaches.push_back(*m);
    }
    void on_status(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::trial_status_t* m) {
        trial_id = m->header.trial_id;
    }
    template <class Pred>
    bool handle_until(Pred done, std::chrono::milliseconds timeout) {
        const auto until = std::chrono::steady_clock::now() + timeout;
        while (!done() && std::chrono::steady_clock::now() < until) lcm.handleTimeout(20);
        return done();
    }
    // Attaches with the nonce (the request signed with the secret, if one is given); returns the reply.
    troupe_lcm::attach_reply_t attach(std::int64_t nonce, const troupe::TrialSecret& secret = {}) {
        replies.clear();
        data.clear();
        troupe_lcm::attach_request_t req{};
        req.robot = "robot1";
        req.client_nonce = nonce;
        secret.sign(req);
        lcm.publish("TROUPE/ATTACH", &req);
        EXPECT_TRUE(handle_until([&] { return !replies.empty(); }, 3s)) << "no attach reply";
        return replies.empty() ? troupe_lcm::attach_reply_t{} : replies.front();
    }
    void answer(const troupe_lcm::robot_data_t& d, std::int64_t step) {
        troupe_lcm::robot_cmd_t cmd{};
        cmd.header = {d.header.trial_id, step, "robot1"};
        lcm.publish("TROUPE/robot1/CMD", &cmd);
    }
};

}  // namespace

// Items the document settles: the first DATA of an attachment is for the reply's step, a fresh
// attach and a same-nonce re-attach after a deadline alike; a repeated answer is counted as
// `repeated`, not as an error; a robot detached at its deadline is told why its commands did not count.
TEST(ProtocolScenario, FirstDataIsTheReplysStepRepeatsAreNotErrorsAndADetachSaysWhy) {
    Scene s;
    const std::string world = s.write_world("w.yaml", kTwoRobots);
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json"), "--seed", "3",
                    "--deadline-ms", "300", "--start-wait-ms", "300", "--pace", "20"},
                   s.log());
    Process robot0({kBin + "/troupe-scripted-robot", "--robot", "robot0", "--lcm-url", s.url(), "--mode", "wander"}, s.log());
    RawRobot raw(s.url());
    ASSERT_TRUE(raw.lcm.good());
    ASSERT_TRUE(raw.handle_until([&] { return raw.trial_id != 0; }, 5s)) << s.log_text();
    std::this_thread::sleep_for(500ms);  // the trial is under way: this is a late attach

    const std::int64_t nonce = 0x5eed;
    const troupe_lcm::attach_reply_t first = raw.attach(nonce);
    ASSERT_TRUE(first.accepted) << first.reason;
    ASSERT_TRUE(raw.handle_until([&] { return !raw.data.empty(); }, 3s));
    EXPECT_EQ(raw.data.front().header.step, first.step) << "the first DATA is for the reply's step";

    // Answer ten steps, each twice: the second of each is a repeat, not an error.
    for (int k = 0; k < 10; ++k) {
        const auto d = raw.data.back();
        raw.answer(d, d.header.step);
        raw.answer(d, d.header.step);
        const std::size_t seen = raw.data.size();
        ASSERT_TRUE(raw.handle_until([&] { return raw.data.size() > seen && raw.data.back().header.step > d.header.step; }, 3s));
    }

    // A command for a wrong step, then silence: detached at the deadline, and told why.
    raw.answer(raw.data.back(), raw.data.back().header.step + 7);
    ASSERT_TRUE(raw.handle_until([&] { return !raw.detaches.empty(); }, 3s)) << s.log_text();
    const std::string& why = raw.detaches.front().reason;
    EXPECT_NE(why.find("within 300 ms"), std::string::npos) << why;
    EXPECT_NE(why.find("1 of its commands were refused"), std::string::npos) << why;
    EXPECT_NE(why.find("it was for step"), std::string::npos) << why;

    // The same nonce again, after that deadline: again the first DATA is the reply's step.
    const troupe_lcm::attach_reply_t again = raw.attach(nonce);
    ASSERT_TRUE(again.accepted);
    ASSERT_TRUE(raw.handle_until([&] { return !raw.data.empty(); }, 3s));
    EXPECT_EQ(raw.data.front().header.step, again.step);
    EXPECT_GT(again.step, first.step);

    troupe_lcm::supervisor_cmd_t end{};
    end.trial_id = raw.trial_id;
    end.action = troupe_lcm::supervisor_cmd_t::END_TRIAL;
    raw.lcm.publish("TROUPE/SUPERVISOR", &end);
    ASSERT_EQ(server.wait_for(20s), 0) << s.log_text();
    const json r = s.results("r.json");
    EXPECT_GE(r["counters"]["repeated"].get<int>(), 10);
    EXPECT_EQ(r["counters"]["stale_step"], 1);
    EXPECT_EQ(r["counters"]["detaches_deadline"], 1);
    EXPECT_EQ(r["robots"][1]["detaches"], 1);
}

// The server's log names the step the attach reply names: a robot attaching while a round is open
// owes nothing for it, and both the reply and the log give the next step.
TEST(ProtocolScenario, TheServerLogsAnAttachAtTheStepItsReplyNames) {
    Scene s;
    const std::string world = s.write_world("w.yaml", kTwoRobots);
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json"), "--start-wait-ms", "300"},
                   s.log());
    // Slow to answer: the server waits for it most of the time, so a round is open when robot1 attaches.
    Process robot0({kBin + "/troupe-scripted-robot", "--robot", "robot0", "--lcm-url", s.url(), "--slow-ms", "40"}, s.log());
    RawRobot raw(s.url());
    ASSERT_TRUE(raw.lcm.good());
    ASSERT_TRUE(raw.handle_until([&] { return raw.trial_id != 0; }, 5s)) << s.log_text();
    std::this_thread::sleep_for(500ms);
    for (std::int64_t nonce : {0x1001, 0x1002}) {
        const troupe_lcm::attach_reply_t reply = raw.attach(nonce);
        ASSERT_TRUE(reply.accepted) << reply.reason;
        ASSERT_TRUE(raw.handle_until([&] { return !raw.data.empty(); }, 3s));
        EXPECT_EQ(raw.data.front().header.step, reply.step);
        const std::string verb = nonce == 0x1001 ? "robot robot1 attached" : "robot robot1 re-attached";
        const std::string said = verb + " at step " + std::to_string(reply.step) + "\n";
        EXPECT_TRUE(s.wait_for_log(said, 3s)) << "no '" << said << "' in\n" << s.log_text();
        EXPECT_EQ(s.log_text().find(verb + " at step " + std::to_string(reply.step - 1) + "\n"), std::string::npos);
        raw.answer(raw.data.front(), raw.data.front().header.step);
    }
    server.kill(SIGTERM);
    server.wait_for(10s);
}

// A robot that stalls past its deadline and then answers the readings resent to it meanwhile is
// late, not an intruder: those answers count as after_detach; a command for a step its attachment
// was never sent is still not_attached.
TEST(ProtocolScenario, LateAnswersOfADetachedAttachmentCountAsAfterDetachNotAsNotAttached) {
    Scene s;
    const std::string world = s.write_world("w.yaml", kTwoRobots);
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json"), "--seed", "3",
                    "--deadline-ms", "400", "--resend-ms", "50", "--start-wait-ms", "300", "--pace", "20"},
                   s.log());
    Process robot0({kBin + "/troupe-scripted-robot", "--robot", "robot0", "--lcm-url", s.url(), "--mode", "wander"}, s.log());
    RawRobot raw(s.url());
    ASSERT_TRUE(raw.lcm.good());
    ASSERT_TRUE(raw.handle_until([&] { return raw.trial_id != 0; }, 5s)) << s.log_text();
    const troupe_lcm::attach_reply_t reply = raw.attach(0x5a11);
    ASSERT_TRUE(reply.accepted) << reply.reason;
    ASSERT_TRUE(raw.handle_until([&] { return !raw.data.empty(); }, 3s));
    for (int k = 0; k < 5; ++k) {
        const auto d = raw.data.back();
        raw.answer(d, d.header.step);
        ASSERT_TRUE(raw.handle_until([&] { return raw.data.back().header.step > d.header.step; }, 3s));
    }
    // The stall: the readings of this step are resent every 50 ms, and queue up unread.
    const std::int64_t stalled_at = raw.data.back().header.step;
    std::this_thread::sleep_for(1200ms);
    raw.data.clear();
    ASSERT_TRUE(raw.handle_until([&] { return !raw.detaches.empty(); }, 3s)) << s.log_text();
    raw.handle_until([] { return false; }, 200ms);
    int answered = 0;
    for (const auto& d : raw.data)
        if (d.header.step == stalled_at) {
            raw.answer(d, d.header.step);
            ++answered;
        }
    ASSERT_GE(answered, 3) << "the readings of the stalled step were resent while it slept";
    raw.answer(raw.data.front(), stalled_at + 50);  // a step this attachment was never sent
    raw.handle_until([] { return false; }, 300ms);

    troupe_lcm::supervisor_cmd_t end{};
    end.trial_id = raw.trial_id;
    end.action = troupe_lcm::supervisor_cmd_t::END_TRIAL;
    raw.lcm.publish("TROUPE/SUPERVISOR", &end);
    ASSERT_EQ(server.wait_for(20s), 0) << s.log_text();
    const json r = s.results("r.json");
    EXPECT_EQ(r["counters"]["detaches_deadline"], 1);
    EXPECT_EQ(r["counters"]["after_detach"].get<int>(), answered) << r["counters"].dump();
    EXPECT_EQ(r["counters"]["not_attached"], 1) << r["counters"].dump();
}

// --time-limit-s replaces the world's safety net; what the world file would refuse, the option refuses.
TEST(ProtocolScenario, TheTimeLimitOnTheCommandLineReplacesTheWorldsAndABadOneIsRefused) {
    Scene s;
    const std::string world = s.write_world("w.yaml", kTwoRobots);
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json"), "--start-wait-ms", "3000",
                    "--time-limit-s", "4.5"},
                   s.log());
    Process robot0({kBin + "/troupe-scripted-robot", "--robot", "robot0", "--lcm-url", s.url()}, s.log());
    Process robot1({kBin + "/troupe-scripted-robot", "--robot", "robot1", "--lcm-url", s.url()}, s.log());
    ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
    const json r = s.results("r.json");
    EXPECT_EQ(r["status"], "truncated");
    EXPECT_EQ(r["end_reason"], "time_limit");
    EXPECT_DOUBLE_EQ(r["time_limit_s"].get<double>(), 4.5);
    EXPECT_NEAR(r["sim_time_s"].get<double>(), 4.5, 0.1 + 1e-9);
    for (const char* bad : {"0", "-3", "2e7", "nan", "inf", "soon"}) {
        Process p({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--time-limit-s", bad}, s.path("bad.txt"));
        EXPECT_EQ(p.wait_for(10s), troupe::kExitUsage) << bad;
        const std::string said = s.text_of("bad.txt");
        EXPECT_NE(said.find("--time-limit-s"), std::string::npos) << bad << ": " << said;
        std::filesystem::remove(s.path("bad.txt"));
    }
    // A limit before one of the world's scripted events would leave it unapplied, as the world file's would.
    const std::string with_event =
        s.write_world("e.yaml", kTwoRobots + "events:\n  - {at_s: 50, event: robot_fail, robot: robot0}\n");
    Process early({kBin + "/troupe-server", with_event, "--lcm-url", s.url(), "--time-limit-s", "20"}, s.path("early.txt"));
    EXPECT_EQ(early.wait_for(10s), troupe::kExitUsage);
    EXPECT_NE(s.text_of("early.txt").find("robot_fail event at step 500"), std::string::npos) << s.text_of("early.txt");
}

// What a robot finds at attach: its gripper in the first DATA (open and down at the trial's start),
// and every device's pose on its body in GEOMETRY, which it may ask for at once without the secret.
TEST(ProtocolScenario, ARobotReadsItsGrippersStateInItsFirstDataAndItsDevicesPosesInGeometry) {
    Scene s;
    const std::string world = s.write_world(
        "w.yaml",
        "name: poses\ntime_limit_s: 3000\narena: {width_m: 6, height_m: 6}\n"
        "home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}\n"
        "pucks: {list: [{x_m: 4, y_m: 4, colour: red}]}\n"
        "robot_models:\n  - name: scout\n    radius_m: 0.2\n    devices:\n"
        "      - {type: laser, pose: [0.1, 0.05, 10], samples: 91, fov_deg: 180, max_range_m: 6}\n"
        "      - {type: blobfinder, pose: [0.12, -0.03, -5], fov_deg: 50, max_range_m: 1.5}\n"
        "      - {type: gripper}\n"
        "robots:\n  - {name: robot0, x_m: 3, y_m: 3, heading_deg: 180}\n"
        "  - {name: robot1, model: scout, x_m: 4, y_m: 1.5, heading_deg: 0}\n");
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json"), "--start-wait-ms", "5000"},
                   s.log());
    RawRobot raw(s.url());
    struct Geometry {
        std::vector<troupe_lcm::world_geometry_t> got;
        void on(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::world_geometry_t* g) { got.push_back(*g); }
    } geometry;
    raw.lcm.subscribe("TROUPE/GEOMETRY", &Geometry::on, &geometry);
    ASSERT_TRUE(raw.handle_until([&] { return raw.trial_id != 0; }, 5s)) << s.log_text();
    const troupe_lcm::attach_reply_t reply = raw.attach(0x9e0);
    ASSERT_TRUE(reply.accepted);
    ASSERT_TRUE(raw.handle_until([&] { return !raw.data.empty(); }, 8s)) << s.log_text();
    const troupe_lcm::gripper_data_t& g = raw.data.front().gripper;
    EXPECT_EQ(g.paddles, troupe_lcm::gripper_data_t::PADDLES_OPEN);
    EXPECT_EQ(g.lift, troupe_lcm::gripper_data_t::LIFT_DOWN);
    EXPECT_EQ(g.beams, 0);
    EXPECT_EQ(raw.data.front().laser.count, 91);

    geometry.got.clear();
    troupe_lcm::supervisor_cmd_t ask{};
    ask.trial_id = 0;  // SEND_GEOMETRY needs neither the trial's id nor a MAC
    ask.action = troupe_lcm::supervisor_cmd_t::SEND_GEOMETRY;
    raw.lcm.publish("TROUPE/SUPERVISOR", &ask);
    ASSERT_TRUE(raw.handle_until([&] { return !geometry.got.empty(); }, 3s)) << s.log_text();
    const troupe_lcm::world_geometry_t& w = geometry.got.front();
    ASSERT_EQ(w.robot_names.at(1), "robot1");
    const troupe_lcm::robot_model_geometry_t& model = w.models.at(static_cast<std::size_t>(w.robot_models.at(1)));
    EXPECT_EQ(model.name, "scout");
    const auto cone_of = [&](const std::string& type) {
        for (const auto& d : model.devices)
            if (d.type == type && d.cones_count == 1) return d;
        ADD_FAILURE() << "no " << type << " in the model";
        return troupe_lcm::device_geometry_t{};
    };
    const double deg = M_PI / 180;
    const auto laser = cone_of("laser");
    EXPECT_NEAR(laser.cone_x_m.at(0), 0.1, 1e-6);
    EXPECT_NEAR(laser.cone_y_m.at(0), 0.05, 1e-6);
    EXPECT_NEAR(laser.cone_yaw_rad.at(0), 10 * deg, 1e-6);
    EXPECT_NEAR(laser.cone_max_range_m.at(0), 6, 1e-6);
    const auto camera = cone_of("blobfinder");
    EXPECT_NEAR(camera.cone_x_m.at(0), 0.12, 1e-6);
    EXPECT_NEAR(camera.cone_y_m.at(0), -0.03, 1e-6);
    EXPECT_NEAR(camera.cone_yaw_rad.at(0), -5 * deg, 1e-6);
    server.kill(SIGTERM);
    server.wait_for(10s);
}

// In real time the server, too, waits for its robots before it steps.
TEST(ProtocolScenario, RealTimeWaitsForTheRobotsBeforeItSteps) {
    Scene s;
    const std::string world = s.write_world("w.yaml", kTwoRobots);
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json"), "--realtime", "10",
                    "--start-wait-ms", "5000"},
                   s.log());
    RawRobot raw(s.url());
    ASSERT_TRUE(raw.handle_until([&] { return raw.trial_id != 0; }, 5s)) << s.log_text();
    std::this_thread::sleep_for(800ms);
    troupe_lcm::attach_request_t req{};
    req.robot = "robot1";
    req.client_nonce = 7;
    raw.lcm.publish("TROUPE/ATTACH", &req);
    ASSERT_TRUE(raw.handle_until([&] { return !raw.replies.empty(); }, 3s));
    EXPECT_EQ(raw.replies.front().step, 0) << "nothing stepped while robot0 and robot1 were missing";
    troupe_lcm::supervisor_cmd_t end{};
    end.trial_id = raw.trial_id;
    end.action = troupe_lcm::supervisor_cmd_t::END_TRIAL;
    raw.lcm.publish("TROUPE/SUPERVISOR", &end);
    ASSERT_EQ(server.wait_for(20s), 0) << s.log_text();
}

namespace {

struct SecretTrial {
    json results;
    int robots_exit = 0;
};

// An env1 trial of four troupe-robot processes with a trial secret; `attack` runs beside it.
// record: the server's recording ("" none).
SecretTrial run_secret_trial(const Scene& s, const std::string& results, const std::function<void(lcm::LCM&)>& attack,
                             const std::string& record = "") {
    const std::string world = troupe::test::env1_with_limit(s, 60);
    troupe::TrialSecret::write_fresh(s.path("secret"));
    std::vector<std::string> args{kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path(results), "--seed", "4",
                                  "--secret-file", s.path("secret"), "--pace", "30"};
    if (!record.empty()) args.insert(args.end(), {"--record", s.path(record)});
    Process server(args, s.log());
    std::vector<std::unique_ptr<Process>> robots;
    for (int i = 0; i < 4; ++i)
        robots.push_back(std::make_unique<Process>(
            std::vector<std::string>{kBin + "/troupe-robot", "--robot", "robot" + std::to_string(i), "--algorithm", "standard",
                                     "--seed", "4", "--lcm-url", s.url(), "--secret-file", s.path("secret")},
            s.log()));
    lcm::LCM lcm(s.url());
    EXPECT_TRUE(lcm.good());
    attack(lcm);
    SecretTrial out;
    EXPECT_EQ(server.wait_for(60s), 0) << s.log_text();
    for (auto& r : robots) out.robots_exit = std::max(out.robots_exit, r->wait_for(10s));
    out.results = s.results(results);
    return out;
}

}  // namespace

// With a trial secret, what a process without it sends is ignored and counted, and so is a
// replay of what the trial's own processes sent; the trial is the one it would have been.
TEST(ProtocolScenario, WithASecretForgedAndReplayedMessagesAreIgnoredAndTheTrialIsUnchanged) {
    Scene s;
    const SecretTrial clean = run_secret_trial(s, "clean.json", [](lcm::LCM&) {});

    troupe::TrialSecret::write_fresh(s.path("wrong-secret"));
    const troupe::TrialSecret wrong = troupe::TrialSecret::from_file(s.path("wrong-secret"));
    struct Heard {
        std::int64_t trial_id = 0, step = 0;
        std::vector<std::uint8_t> robot1_command;  // one of robot1's signed commands, as sent
        std::int64_t robot1_command_step = -1;
        void status(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::trial_status_t* m) {
            trial_id = m->header.trial_id;
            step = m->header.step;
        }
        void command(const lcm::ReceiveBuffer* rbuf, const std::string&, const troupe_lcm::robot_cmd_t* m) {
            if (!robot1_command.empty() || m->header.step < 30) return;
            const auto* b = static_cast<const std::uint8_t*>(rbuf->data);
            robot1_command.assign(b, b + rbuf->data_size);
            robot1_command_step = m->header.step;
        }
    } heard;
    const SecretTrial attacked = run_secret_trial(s, "attacked.json", [&](lcm::LCM& lcm) {
        lcm.subscribe("TROUPE/STATUS", &Heard::status, &heard);
        lcm.subscribe("TROUPE/robot1/CMD", &Heard::command, &heard);
        const auto until = [&](auto done) {
            for (int k = 0; k < 400 && !done(); ++k) lcm.handleTimeout(10);
            return done();
        };
        ASSERT_TRUE(until([&] { return heard.step >= 50 && !heard.robot1_command.empty(); })) << s.log_text();
        // A forged end of the trial: unsigned, and signed with another secret.
        troupe_lcm::supervisor_cmd_t end{};
        end.trial_id = heard.trial_id;
        end.action = troupe_lcm::supervisor_cmd_t::END_TRIAL;
        end.sequence = 1;
        lcm.publish("TROUPE/SUPERVISOR", &end);
        wrong.sign(end);
        lcm.publish("TROUPE/SUPERVISOR", &end);
        // A forged command for another robot: full speed for robot2.
        troupe_lcm::robot_cmd_t cmd{};
        cmd.header = {heard.trial_id, heard.step, "robot2"};
        cmd.position2d.vx_mps = 1.0;
        lcm.publish("TROUPE/robot2/CMD", &cmd);  // unsigned
        wrong.sign(cmd);
        lcm.publish("TROUPE/robot2/CMD", &cmd);  // signed with another secret
        // A forged detach of robot3.
        troupe_lcm::detach_t detach{};
        detach.header = {heard.trial_id, heard.step, "robot3"};
        detach.reason = "forged";
        wrong.sign(detach);
        lcm.publish("TROUPE/DETACH", &detach);
        // robot1's own command of an earlier step, sent again.
        lcm.publish("TROUPE/robot1/CMD", heard.robot1_command.data(), static_cast<unsigned>(heard.robot1_command.size()));
        // A supervisor with the secret pauses and resumes; its pause, sent again, is refused (or the trial would hang).
        troupe::SupervisorSigner supervisor(troupe::TrialSecret::from_file(s.path("secret")));
        troupe_lcm::supervisor_cmd_t pause{};
        pause.trial_id = heard.trial_id;
        pause.action = troupe_lcm::supervisor_cmd_t::PAUSE;
        supervisor.sign(pause);
        troupe_lcm::supervisor_cmd_t resume = pause;
        resume.action = troupe_lcm::supervisor_cmd_t::RESUME;
        supervisor.sign(resume);
        lcm.publish("TROUPE/SUPERVISOR", &pause);
        lcm.publish("TROUPE/SUPERVISOR", &resume);
        lcm.handleTimeout(100);
        lcm.publish("TROUPE/SUPERVISOR", &pause);
    }, "attacked.tlog");
    EXPECT_GT(heard.robot1_command_step, 0);
    const json& a = clean.results;
    const json& b = attacked.results;
    EXPECT_EQ(a["status"], b["status"]);
    EXPECT_EQ(a["steps"], b["steps"]);
    EXPECT_EQ(a["state_hash"], b["state_hash"]) << "the attacked trial took another course";
    EXPECT_EQ(a["deposits"], b["deposits"]);
    EXPECT_EQ(a["util_final"], b["util_final"]);
    EXPECT_EQ(b["end_reason"], "time_limit") << "a forged END_TRIAL ended the trial";
    EXPECT_EQ(b["counters"]["bad_mac"], 5) << "two forged ends, two forged commands, a forged detach";
    EXPECT_EQ(b["counters"]["replayed"], 1) << "the pause sent again";
    EXPECT_GE(b["counters"]["stale_step"].get<int>(), 1) << "robot1's old command sent again";
    EXPECT_EQ(a["counters"]["bad_mac"], 0);
    EXPECT_EQ(a["counters"]["stale_step"], 0);
    EXPECT_EQ(b["robots"][3]["detaches"], 0);
    EXPECT_EQ(clean.robots_exit, 0);
    EXPECT_EQ(attacked.robots_exit, 0);

    // Its compact recording keeps each command whose MAC verified without it, and the forged ones as they
    // came, apart: no refused command reads as one the server took.
    Process exporter({kBin + "/troupe-view", "export", s.path("attacked.tlog"), "--out", s.path("attacked.lcmlog")}, s.log());
    ASSERT_EQ(exporter.wait_for(30s), 0) << s.log_text();
    lcm::LogFile log(s.path("attacked.lcmlog"), "r");
    ASSERT_TRUE(log.good());
    int bare = 0, with_mac = 0, refused_unsigned = 0, refused_signed = 0, replayed = 0;
    auto ends_with = [](const std::string& c, const std::string& tail) {
        return c.size() >= tail.size() && c.compare(c.size() - tail.size(), tail.size(), tail) == 0;
    };
    while (const lcm::LogEvent* e = log.readNextEvent()) {
        const bool refused = ends_with(e->channel, "/CMD_REFUSED");
        if (!refused && !ends_with(e->channel, "/CMD")) continue;
        troupe_lcm::robot_cmd_t cmd{};
        ASSERT_GT(cmd.decode(e->data, 0, e->datalen), 0);
        if (refused) {
            EXPECT_EQ(e->channel, "TROUPE/robot2/CMD_REFUSED");
            EXPECT_EQ(cmd.position2d.vx_mps, 1.0);
            (cmd.mac_size == 0 ? refused_unsigned : refused_signed) += 1;
            continue;
        }
        (cmd.mac_size == 0 ? bare : with_mac) += 1;
        if (e->channel == "TROUPE/robot1/CMD" && cmd.header.step == heard.robot1_command_step) ++replayed;
    }
    EXPECT_EQ(refused_unsigned, 1);
    EXPECT_EQ(refused_signed, 1);
    EXPECT_EQ(with_mac, 0) << "every command on a robot's CMD is one whose MAC verified, kept without it";
    EXPECT_GE(bare, 4 * b["steps"].get<int>()) << "every command the robots sent, verified";
    EXPECT_GE(replayed, 2) << "robot1's command, and the same command sent again (its MAC verifies; its step is old)";
}

// A robot without the trial's secret is refused at attach, and told why.
TEST(ProtocolScenario, WithASecretARobotWithoutItIsRefusedAndToldWhy) {
    Scene s;
    const std::string world = s.write_world("w.yaml", kTwoRobots);
    troupe::TrialSecret::write_fresh(s.path("secret"));
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json"), "--secret-file",
                    s.path("secret"), "--start-wait-ms", "20000"},  // still waiting when stopped
                   s.log());
    Process robot({kBin + "/troupe-robot", "--robot", "robot0", "--algorithm", "standard", "--lcm-url", s.url()}, s.log());
    EXPECT_EQ(robot.wait_for(10s), troupe::kExitUsage) << s.log_text();
    EXPECT_NE(s.log_text().find("no valid MAC"), std::string::npos) << s.log_text();
    // With the wrong secret its refusals name no trial, so it keeps asking (they might answer someone
    // else's unsigned request with its nonce) until its attach timeout, then says what is wrong; with --wait too.
    troupe::TrialSecret::write_fresh(s.path("wrong-secret"));
    Process wrong({kBin + "/troupe-robot", "--robot", "robot1", "--algorithm", "standard", "--lcm-url", s.url(), "--secret-file",
                   s.path("wrong-secret"), "--attach-timeout-ms", "1500", "--wait"},
                  s.log());
    EXPECT_EQ(wrong.wait_for(10s), troupe::kExitUsage) << s.log_text();
    EXPECT_NE(s.log_text().find("robot1: every attach request was refused for its MAC"), std::string::npos) << s.log_text();
    EXPECT_NE(s.log_text().find("is --secret-file the trial's secret?"), std::string::npos) << s.log_text();
    server.kill(SIGTERM);
    EXPECT_EQ(server.wait_for(10s), troupe::kExitServerStopped);
    EXPECT_GE(s.results("r.json")["counters"]["bad_mac"].get<int>(), 1);
}

// With a secret, signed messages of the trial's own robot sent again are refused: an attach
// request of an attachment a newer one replaced, a detach of that earlier attachment, and in
// real time (where any step goes) a command of a step already taken.
TEST(ProtocolScenario, WithASecretReplayedAttachesDetachesAndRealTimeCommandsAreRefused) {
    Scene s;
    const std::string world = s.write_world("w.yaml", kTwoRobots);
    troupe::TrialSecret::write_fresh(s.path("secret"));
    const troupe::TrialSecret secret = troupe::TrialSecret::from_file(s.path("secret"));
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json"), "--secret-file",
                    s.path("secret"), "--realtime", "5", "--start-wait-ms", "200"},
                   s.log());
    RawRobot raw(s.url());
    ASSERT_TRUE(raw.handle_until([&] { return raw.trial_id != 0; }, 5s)) << s.log_text();
    ASSERT_TRUE(raw.attach(1111, secret).accepted);
    ASSERT_TRUE(raw.handle_until([&] { return raw.data.size() >= 3; }, 3s));
    troupe_lcm::robot_cmd_t cmd{};
    cmd.header = {raw.trial_id, raw.data.back().header.step, "robot1"};
    cmd.position2d.vx_mps = 0.2;
    secret.sign(cmd);
    raw.lcm.publish("TROUPE/robot1/CMD", &cmd);
    raw.lcm.publish("TROUPE/robot1/CMD", &cmd);  // the same step again: a replay (1)
    troupe_lcm::detach_t leave{};
    leave.header = {raw.trial_id, cmd.header.step, "robot1"};
    leave.client_nonce = 1111;
    leave.reason = "first process leaving";
    secret.sign(leave);

    // A second process takes robot1 over; the first one's request and goodbye, sent again, change nothing.
    ASSERT_TRUE(raw.attach(2222, secret).accepted);
    const troupe_lcm::attach_reply_t old = raw.attach(1111, secret);  // (2)
    EXPECT_FALSE(old.accepted);
    EXPECT_NE(old.reason.find("replaced"), std::string::npos) << old.reason;
    raw.lcm.publish("TROUPE/DETACH", &leave);  // (3)
    raw.handle_until([] { return false; }, 300ms);

    troupe::SupervisorSigner supervisor(secret);
    troupe_lcm::supervisor_cmd_t end{};
    end.trial_id = raw.trial_id;
    end.action = troupe_lcm::supervisor_cmd_t::END_TRIAL;
    supervisor.sign(end);
    raw.lcm.publish("TROUPE/SUPERVISOR", &end);
    ASSERT_EQ(server.wait_for(20s), 0) << s.log_text();
    const json r = s.results("r.json");
    EXPECT_EQ(r["end_reason"], "supervisor");
    EXPECT_EQ(r["counters"]["replayed"], 3);
    EXPECT_EQ(r["counters"]["detaches_requested"], 0) << "the old goodbye ended the new attachment";
    EXPECT_EQ(r["counters"]["attaches"], 2);
    EXPECT_EQ(r["counters"]["bad_mac"], 0);
}

namespace {

// Every attach request robot1's processes send, as sent (a recording an attacker could replay).
struct AttachRecorder {
    lcm::LCM lcm;
    std::mutex mutex;
    std::vector<std::pair<std::int64_t, std::vector<std::uint8_t>>> requests;  // the first of each nonce
    std::vector<troupe_lcm::attach_reply_t> replies;
    std::atomic<bool> done{false};
    std::thread listener;

    explicit AttachRecorder(const std::string& url) : lcm(url) {
        lcm.subscribe("TROUPE/ATTACH", &AttachRecorder::on_request, this);
        lcm.subscribe("TROUPE/ATTACH_REPLY", &AttachRecorder::on_reply, this);
        listener = std::thread([this] { while (!done) lcm.handleTimeout(20); });
    }
    ~AttachRecorder() {
        done = true;
        listener.join();
    }
    void on_request(const lcm::ReceiveBuffer* rbuf, const std::string&, const troupe_lcm::attach_request_t* m) {
        if (m->robot != "robot1") return;
        std::lock_guard<std::mutex> lock(mutex);
        for (const auto& r : requests)
            if (r.first == m->client_nonce) return;
        const auto* b = static_cast<const std::uint8_t*>(rbuf->data);
        requests.emplace_back(m->client_nonce, std::vector<std::uint8_t>(b, b + rbuf->data_size));
    }
    void on_reply(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::attach_reply_t* m) {
        std::lock_guard<std::mutex> lock(mutex);
        if (m->robot == "robot1") replies.push_back(*m);
    }
    std::size_t nonces() {
        std::lock_guard<std::mutex> lock(mutex);
        return requests.size();
    }
};

}  // namespace

// With a secret every attachment has a nonce of its own, and a request of one that has ended never
// attaches again: a robot process with --wait that is detached at its deadline comes back with a
// fresh nonce, and once it is killed, its recorded requests, sent again, are refused and counted
// (they once re-attached the gone robot each time, a deadline lost each).
TEST(ProtocolScenario, WithASecretARecordedAttachRequestOfAGoneRobotIsRefusedForGood) {
    Scene s;
    const std::string world = s.write_world("w.yaml", kTwoRobots);
    troupe::TrialSecret::write_fresh(s.path("secret"));
    const troupe::TrialSecret secret = troupe::TrialSecret::from_file(s.path("secret"));
    AttachRecorder recorder(s.url());
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json"), "--seed", "3",
                    "--secret-file", s.path("secret"), "--deadline-ms", "300", "--start-wait-ms", "5000", "--pace", "20"},
                   s.log());
    const auto robot = [&](const std::string& name) {
        return std::make_unique<Process>(std::vector<std::string>{kBin + "/troupe-scripted-robot", "--robot", name, "--lcm-url",
                                                                  s.url(), "--mode", "wander", "--wait", "--secret-file",
                                                                  s.path("secret")},
                                         s.log());
    };
    auto robot0 = robot("robot0");
    auto robot1 = robot("robot1");
    ASSERT_TRUE(s.wait_for_log("robot robot1 attached", 10s)) << s.log_text();
    std::this_thread::sleep_for(300ms);

    // Stopped past its deadline, then let go: it is detached, and attaches again with a new nonce.
    robot1->kill(SIGSTOP);
    ASSERT_TRUE(s.wait_for_log("robot robot1 detached", 5s)) << s.log_text();
    robot1->kill(SIGCONT);
    for (int k = 0; k < 200 && recorder.nonces() < 2; ++k) std::this_thread::sleep_for(20ms);
    ASSERT_EQ(recorder.nonces(), 2u) << "a fresh nonce for the new attachment\n" << s.log_text();
    std::this_thread::sleep_for(500ms);
    ASSERT_TRUE(robot1->running()) << "its new attachment was refused\n" << s.log_text();

    // Gone for good: killed, and detached at its deadline.
    robot1->kill(SIGKILL);
    robot1->wait_for(2s);
    const auto detaches = [&] {
        const std::string log = s.log_text();
        int n = 0;
        for (auto at = log.find("robot robot1 detached"); at != std::string::npos; at = log.find("robot robot1 detached", at + 1)) ++n;
        return n;
    };
    for (int k = 0; k < 250 && detaches() < 2; ++k) std::this_thread::sleep_for(20ms);
    ASSERT_EQ(detaches(), 2) << s.log_text();
    lcm::LCM lcm(s.url());
    const auto requests = [&] {
        std::lock_guard<std::mutex> lock(recorder.mutex);
        return recorder.requests;
    }();
    for (int round = 0; round < 3; ++round) {
        for (const auto& r : requests) lcm.publish("TROUPE/ATTACH", r.second.data(), static_cast<unsigned>(r.second.size()));
        std::this_thread::sleep_for(400ms);
    }
    {
        std::lock_guard<std::mutex> lock(recorder.mutex);
        int refused = 0;
        for (const auto& reply : recorder.replies)
            if (!reply.accepted && reply.reason.find("has ended") != std::string::npos) ++refused;
        EXPECT_EQ(refused, 6) << "each replay answered with a refusal";
    }

    troupe::SupervisorSigner supervisor(secret);
    troupe_lcm::supervisor_cmd_t end{};
    end.trial_id = [&] {
        std::lock_guard<std::mutex> lock(recorder.mutex);
        return recorder.replies.front().trial_id;
    }();
    end.action = troupe_lcm::supervisor_cmd_t::END_TRIAL;
    supervisor.sign(end);
    lcm.publish("TROUPE/SUPERVISOR", &end);
    ASSERT_EQ(server.wait_for(20s), 0) << s.log_text();
    EXPECT_EQ(robot0->wait_for(5s), 0);
    const json r = s.results("r.json");
    EXPECT_EQ(r["counters"]["attaches"], 3) << "robot0, robot1, robot1 again: no replay attached";
    EXPECT_EQ(r["counters"]["replayed"], 6);
    EXPECT_EQ(r["robot_detaches"]["robot1"], 2);
    EXPECT_EQ(r["counters"]["detaches_deadline"], 2);
}

// An unsigned attach request carrying a signed robot's nonce (heard on the wire), sent before the
// robot's own, is refused for its MAC, and the refusal names no trial: the robot, which signs its
// requests, does not take it for its own, attaches, and the trial completes (it once exited 2).
// The robot (started with extra, then given ahead_ms alone) asks before the server is up; an
// attacker who heard its nonce sends unsigned requests with it, before and as the server starts.
static void expect_a_forged_unsigned_request_does_not_turn_the_robot_away(const std::vector<std::string>& extra,
                                                                          std::chrono::milliseconds ahead) {
    Scene s;
    const std::string world = s.write_world("w.yaml",
        "name: protocol\ntime_limit_s: 20\narena: {width_m: 6, height_m: 6}\n"
        "home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 6}\n"
        "pucks: {list: [{x_m: 4, y_m: 4, colour: red}]}\n"
        "robots:\n  - {name: robot1, x_m: 4, y_m: 1.5, heading_deg: 0}\n");
    troupe::TrialSecret::write_fresh(s.path("secret"));
    AttachRecorder recorder(s.url());
    // The robot first: it asks while no server is there yet, and the attacker hears its nonce.
    std::vector<std::string> argv{kBin + "/troupe-robot", "--robot", "robot1", "--algorithm", "standard", "--lcm-url", s.url(),
                                  "--secret-file", s.path("secret")};
    argv.insert(argv.end(), extra.begin(), extra.end());
    Process robot(argv, s.log());
    for (int k = 0; k < 200 && recorder.nonces() == 0; ++k) std::this_thread::sleep_for(20ms);
    ASSERT_EQ(recorder.nonces(), 1u) << s.log_text();
    std::this_thread::sleep_for(ahead);
    troupe_lcm::attach_request_t forged{};
    forged.robot = "robot1";
    forged.client_nonce = recorder.requests.front().first;
    lcm::LCM lcm(s.url());
    for (int k = 0; k < 20; ++k) {  // well ahead of the robot's next request (every 250 ms)
        lcm.publish("TROUPE/ATTACH", &forged);
        std::this_thread::sleep_for(5ms);
    }
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--results", s.path("r.json"), "--seed", "3",
                    "--secret-file", s.path("secret")},
                   s.log());
    for (int k = 0; k < 300; ++k) {  // the first requests the server hears are the attacker's
        lcm.publish("TROUPE/ATTACH", &forged);
        std::this_thread::sleep_for(5ms);
    }
    ASSERT_EQ(server.wait_for(60s), 0) << s.log_text();
    EXPECT_EQ(robot.wait_for(10s), 0) << s.log_text();
    const json r = s.results("r.json");
    EXPECT_TRUE(r["complete"].get<bool>());
    EXPECT_EQ(r["counters"]["attaches"], 1);
    EXPECT_GE(r["counters"]["bad_mac"].get<int>(), 1) << "the forged requests were refused";
    EXPECT_EQ(r["robots"][0]["steps_reported"], r["steps"]) << "the robot drove the whole trial";
    std::lock_guard<std::mutex> lock(recorder.mutex);
    for (const auto& reply : recorder.replies)
        if (!reply.accepted) {
            EXPECT_EQ(reply.trial_id, 0) << "a refusal of a request's MAC names no trial";
        }
}

TEST(ProtocolScenario, WithASecretAnUnsignedRequestWithARobotsNonceSentFirstDoesNotTurnTheRobotAway) {
    expect_a_forged_unsigned_request_does_not_turn_the_robot_away({}, 0ms);
}

// A robot that waits for its server (--wait) longer than its attach timeout: the first refusal it
// hears, the forged request's, came long after it began to ask, and must not count as its own.
TEST(ProtocolScenario, WithASecretARobotWaitingLongForItsServerIsNotTurnedAwayByAForgedRequestsRefusal) {
    expect_a_forged_unsigned_request_does_not_turn_the_robot_away({"--wait", "--attach-timeout-ms", "400"}, 900ms);
}

namespace {

// The line troupe-robot prints at exit with a secret, for robot: {unsigned, bad MAC, replayed}, the last one in text.
std::optional<std::array<long long, 3>> drops_of(const std::string& text, const std::string& robot) {
    const std::string head = "troupe-robot: " + robot + ": server messages dropped: ";
    const auto at = text.rfind(head);
    if (at == std::string::npos) return std::nullopt;
    std::array<long long, 3> d{};
    if (std::sscanf(text.c_str() + at + head.size(), "%lld unsigned, %lld bad MAC, %lld replayed", &d[0], &d[1], &d[2]) != 3)
        return std::nullopt;
    return d;
}

std::vector<std::uint8_t> bytes_of(const lcm::ReceiveBuffer* rbuf) {
    const auto* b = static_cast<const std::uint8_t*>(rbuf->data);
    return {b, b + rbuf->data_size};
}

}  // namespace

// With a trial secret the server signs what robots act on. A process without the secret sends
// robot1 false readings and the trial's end (a FINISHED STATUS of a later step), unsigned and
// signed with another secret, tells robot2 it is detached, and sends again the trial's own signed
// messages (robot2's DATA on robot1's channel, an early STATUS): the robots drop and count it all,
// none leaves, and the trial is the one it would have been.
TEST(ProtocolScenario, WithASecretForgedReadingsStatusAndDetachChangeNothingForTheRobots) {
    Scene s;
    const SecretTrial clean = run_secret_trial(s, "clean.json", [](lcm::LCM&) {});
    const std::string clean_log = s.log_text();

    troupe::TrialSecret::write_fresh(s.path("wrong-secret"));
    const troupe::TrialSecret wrong = troupe::TrialSecret::from_file(s.path("wrong-secret"));
    constexpr int kTimes = 3;
    struct Heard {
        std::int64_t trial_id = 0, step = 0;
        std::vector<std::uint8_t> early_status, robot2_data;  // the trial's own signed messages, as sent
        void status(const lcm::ReceiveBuffer* rbuf, const std::string&, const troupe_lcm::trial_status_t* m) {
            trial_id = m->header.trial_id;
            step = m->header.step;
            if (early_status.empty()) early_status = bytes_of(rbuf);
        }
        void data(const lcm::ReceiveBuffer* rbuf, const std::string&, const troupe_lcm::robot_data_t*) { robot2_data = bytes_of(rbuf); }
    } heard;
    const SecretTrial attacked = run_secret_trial(s, "attacked.json", [&](lcm::LCM& lcm) {
        lcm.subscribe("TROUPE/STATUS", &Heard::status, &heard);
        lcm.subscribe("TROUPE/robot2/DATA", &Heard::data, &heard);
        const auto until = [&](auto done) {
            for (int k = 0; k < 400 && !done(); ++k) lcm.handleTimeout(10);
            return done();
        };
        ASSERT_TRUE(until([&] { return heard.step >= 50 && !heard.robot2_data.empty(); })) << s.log_text();
        // robot1's readings of the next step: its gripper full of a puck, its laser blind.
        troupe_lcm::robot_data_t data{};
        data.header = {heard.trial_id, heard.step + 1, "robot1"};
        data.gripper.beams = 3;
        data.gripper.stored = 1;
        data.laser.count = 3;
        data.laser.ranges_m = {0.01f, 0.01f, 0.01f};
        // The trial's end, at a later step.
        troupe_lcm::trial_status_t end{};
        end.header = {heard.trial_id, heard.step + 5, ""};
        end.state = troupe_lcm::trial_status_t::FINISHED;
        end.end_reason = "all_pucks_home";
        // robot2 told it is detached.
        troupe_lcm::detach_t detach{};
        detach.header = {heard.trial_id, heard.step, "robot2"};
        detach.from_server = true;
        detach.reason = "forged";
        std::vector<std::uint8_t> data_wrong, end_wrong;
        wrong.with_mac(data, data_wrong);
        wrong.with_mac(end, end_wrong);
        for (int k = 0; k < kTimes; ++k) {
            lcm.publish("TROUPE/robot1/DATA", &data);
            lcm.publish("TROUPE/robot1/DATA", data_wrong.data(), static_cast<unsigned>(data_wrong.size()));
            lcm.publish("TROUPE/STATUS", &end);
            lcm.publish("TROUPE/STATUS", end_wrong.data(), static_cast<unsigned>(end_wrong.size()));
            lcm.publish("TROUPE/DETACH", &detach);
            lcm.publish("TROUPE/robot1/DATA", heard.robot2_data.data(), static_cast<unsigned>(heard.robot2_data.size()));
            lcm.publish("TROUPE/STATUS", heard.early_status.data(), static_cast<unsigned>(heard.early_status.size()));
            lcm.handleTimeout(30);
        }
    });
    const json& a = clean.results;
    const json& b = attacked.results;
    EXPECT_EQ(a["status"], b["status"]);
    EXPECT_EQ(a["steps"], b["steps"]);
    EXPECT_EQ(a["state_hash"], b["state_hash"]) << "the forged readings changed the trial's course";
    EXPECT_EQ(a["deposits"], b["deposits"]);
    EXPECT_EQ(b["end_reason"], "time_limit") << "a robot took the forged end for the trial's";
    for (int i = 0; i < 4; ++i) EXPECT_EQ(b["robots"][i]["detaches"], 0) << "robot" << i << " left the trial";
    EXPECT_EQ(clean.robots_exit, 0);
    EXPECT_EQ(attacked.robots_exit, 0);

    const std::string log = s.log_text();
    for (int i = 0; i < 4; ++i) {
        const std::string robot = "robot" + std::to_string(i);
        const auto before = drops_of(clean_log, robot);
        ASSERT_TRUE(before) << "no drops line for " << robot << " in\n" << clean_log;
        EXPECT_EQ(*before, (std::array<long long, 3>{0, 0, 0})) << robot << " dropped messages of the trial's own server";
        const auto after = drops_of(log, robot);
        ASSERT_TRUE(after) << log;
        // Every robot hears every STATUS; robot1 its DATA channel too, robot2 the DETACH.
        const long long data = robot == "robot1" ? kTimes : 0, detach = robot == "robot2" ? kTimes : 0;
        EXPECT_EQ((*after)[0], kTimes + data + detach) << robot << ": unsigned";
        EXPECT_EQ((*after)[1], kTimes + data) << robot << ": bad MAC";
        EXPECT_GE((*after)[2], kTimes + data) << robot << ": the early STATUS sent again (and robot2's DATA to robot1)";
    }
}

// A robot with a secret whose server has none hears only unsigned replies, takes none, and says so.
TEST(ProtocolScenario, ARobotWithASecretSaysSoWhenTheServerSignsNothing) {
    Scene s;
    const std::string world = s.write_world("w.yaml", kTwoRobots);
    troupe::TrialSecret::write_fresh(s.path("secret"));
    Process server({kBin + "/troupe-server", world, "--lcm-url", s.url(), "--start-wait-ms", "20000"}, s.log());
    Process robot({kBin + "/troupe-robot", "--robot", "robot1", "--algorithm", "standard", "--lcm-url", s.url(), "--secret-file",
                   s.path("secret"), "--attach-timeout-ms", "1500"},
                  s.log());
    EXPECT_EQ(robot.wait_for(10s), troupe::kExitUsage) << s.log_text();
    EXPECT_NE(s.log_text().find("attach replies carried no MAC, so none was taken: it runs without a trial secret"),
              std::string::npos)
        << s.log_text();
    const auto drops = drops_of(s.log_text(), "robot1");
    ASSERT_TRUE(drops) << s.log_text();
    EXPECT_GE((*drops)[0], 2) << "the unsigned replies";
    server.kill(SIGTERM);
    EXPECT_EQ(server.wait_for(10s), troupe::kExitServerStopped);
}
