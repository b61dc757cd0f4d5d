// The controller's behaviours and algorithm state, step by step, from
// hand-made readings: timer rule, draws, random walk, avoidance, servo, homing.
#include "controller.hpp"
#include "param_keys.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace troupe::client;
using B = Behaviour;

namespace {

constexpr double kPi = 3.14159265358979323846;
const HomeRegion kHome{0.0, 1.0, 0.0, 8.0};

Readings open_field() {
    Readings r;
    r.laser.min_angle_rad = -kPi / 2;
    r.laser.resolution_rad = kPi / 180;
    r.laser.max_range_m = 8;
    r.laser.ranges_m.assign(181, 5.0f);
    r.gps = {5.0, 4.0, 0.0};
    return r;
}

Readings with_puck(PuckColour c, double range_m = 0.8, double bearing_rad = 0.0) {
    Readings r = open_field();
    r.blobs.push_back({c, range_m, bearing_rad, 100, 160});
    return r;
}

// The algorithm's reported value of that name (robot_state_t's named values).
double value(const Controller& c, std::string_view name) {
    const auto& names = c.algorithm().definition().values;
    std::vector<double> v(names.size());
    c.algorithm().report(v);
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return v[i];
    ADD_FAILURE() << c.algorithm().name() << " reports no " << name;
    return std::nan("");
}

void set(ControllerParams& p, const char* key, double v) {
    const ParamKey* k = find_param_key(key);
    ASSERT_NE(k, nullptr) << key;
    k->set(p, v);
}

std::unique_ptr<Controller> make(const std::string& algorithm, ControllerParams p = {}, std::uint64_t seed = 1) {
    return std::make_unique<Controller>("robot0", make_algorithm(algorithm, p), p, kHome, seed);
}

}  // namespace

TEST(TimerBased, TheStudysExampleTimer800WithAlarms0_750_1500) {
    for (const auto& [colour, expect_servo, timer_after] :
         {std::tuple{PuckColour::Red, true, 0L}, std::tuple{PuckColour::Green, true, 750L},
          std::tuple{PuckColour::Blue, false, 800L}}) {
        SCOPED_TRACE(name_of(colour));
        auto c = make("timer");
        for (int k = 0; k < 800; ++k) c->step(open_field());  // Timer reaches 800
        ASSERT_EQ(value(*c, "timer_steps"), 800);
        const Decision& d = c->step(with_puck(colour));
        EXPECT_EQ(d.behaviour == B::VisualServo, expect_servo);
        if (!expect_servo) {
            EXPECT_EQ(d.behaviour, B::RandomWalk);
        }
        EXPECT_EQ(value(*c, "timer_steps"), static_cast<double>(timer_after + 1));  // +1 for this step
    }
}

TEST(TimerBased, GreaterOrEqualPursuesLessIgnores) {
    auto at = make("timer"), below = make("timer");
    for (int k = 0; k < 750; ++k) at->step(open_field());
    for (int k = 0; k < 749; ++k) below->step(open_field());
    EXPECT_EQ(at->step(with_puck(PuckColour::Green)).behaviour, B::VisualServo);  // 750 >= 750
    EXPECT_EQ(below->step(with_puck(PuckColour::Green)).behaviour, B::RandomWalk);  // 749 < 750
}

TEST(TimerBased, AlarmsComeFromTheParameters) {
    ControllerParams p;
    set(p, "timer.alarm_steps.green", 5);
    set(p, "timer.alarm_steps.blue", 10);
    auto c = make("timer", p);
    for (int k = 0; k < 5; ++k) c->step(open_field());
    EXPECT_EQ(c->step(with_puck(PuckColour::Green)).behaviour, B::VisualServo);
}

TEST(Probabilistic, IgnoreFrequencyMatchesPIgnore) {
    ControllerParams p;
    for (const auto& [colour, prob] : {std::pair{PuckColour::Red, 0.0}, std::pair{PuckColour::Green, 0.065},
                                       std::pair{PuckColour::Blue, 0.12}}) {
        SCOPED_TRACE(name_of(colour));
        auto c = make("probabilistic", p, 99);
        const int n = 20000;
        int ignored = 0;
        for (int k = 0; k < n; ++k) ignored += c->step(with_puck(colour)).behaviour == B::RandomWalk;
        const double sd = std::sqrt(prob * (1 - prob) / n);
        EXPECT_NEAR(static_cast<double>(ignored) / n, prob, 4 * sd + 1e-9);
    }
}

TEST(Probabilistic, DropFrequencyMatchesPDropAndAZeroNeverDrops) {
    ControllerParams p;
    set(p, "probabilistic.p_drop.green", 0.3);
    for (const auto& [colour, prob] : {std::pair{PuckColour::Red, 0.0}, std::pair{PuckColour::Green, 0.3}}) {
        SCOPED_TRACE(name_of(colour));
        auto c = make("probabilistic", p, 5);
        // Grasp a puck of this colour: beam on with it in view.
        Readings grasping = with_puck(colour, 0.2);
        grasping.gripper = {false, false, true, false, true, 0};
        c->step(grasping);
        ASSERT_EQ(c->last().carried, colour);
        Readings carrying = open_field();  // closed, raised, puck between the paddles, outside home
        carrying.gripper = {false, true, false, true, true, 1};
        const int n = 20000;
        int drops = 0, trials = 0;
        for (int k = 0; k < n; ++k) {
            const Decision& d = c->step(carrying);
            if (d.network_row < 0) continue;  // the grasp finishing, not a homing decision
            ++trials;
            if (d.behaviour == B::DropPuck) {
                ++drops;
                c = make("probabilistic", p, 5 + static_cast<std::uint64_t>(k) + 1);  // fresh robot, same puck
                c->step(grasping);
            }
        }
        ASSERT_GT(trials, n / 2);
        const double sd = std::sqrt(prob * (1 - prob) / trials);
        EXPECT_NEAR(static_cast<double>(drops) / trials, prob, 4 * sd + 1e-9);
    }
}

TEST(Probabilistic, DrawsAreFreshEveryStepAndSeeded) {
    auto a = make("probabilistic", {}, 3), b = make("probabilistic", {}, 3);
    std::set<double> seen;
    for (int k = 0; k < 100; ++k) {
        a->step(open_field());
        b->step(open_field());
        EXPECT_EQ(value(*a, "ignore_draw"), value(*b, "ignore_draw"));
        EXPECT_GT(value(*a, "ignore_draw"), 0.0);
        EXPECT_LE(value(*a, "ignore_draw"), 1.0);
        seen.insert(value(*a, "ignore_draw"));
    }
    EXPECT_EQ(seen.size(), 100u);
}

TEST(RandomWalk, RatesStayWithin20DegPerSecondAndChangeEvery20Steps) {
    auto c = make("standard");
    std::vector<double> rates;
    for (int k = 0; k < 400; ++k) {
        const Decision& d = c->step(open_field());
        ASSERT_EQ(d.behaviour, B::RandomWalk);
        EXPECT_LE(std::abs(d.command.turn_radps), 20 * kPi / 180 + 1e-12);
        EXPECT_NEAR(d.command.forward_mps, 0.3, 1e-12);
        rates.push_back(d.command.turn_radps);
    }
    for (std::size_t k = 1; k < rates.size(); ++k) {
        if (k % 20 == 0) EXPECT_NE(rates[k], rates[k - 1]) << k;
        else EXPECT_EQ(rates[k], rates[k - 1]) << k;
    }
}

TEST(CollisionAvoidance, TurnsAwayFromTheObstaclesSideFor15Steps) {
    for (int side : {+1, -1}) {
        SCOPED_TRACE(side);
        auto c = make("standard");
        Readings blocked = open_field();
        blocked.laser.ranges_m[side > 0 ? 110 : 70] = 0.4f;  // 20 deg left or right: in the way
        int turning = 0;
        const Decision& first = c->step(blocked);
        ASSERT_EQ(first.behaviour, B::CollisionAvoidance);
        for (int k = 0; k < 15; ++k) {
            const Decision& d = k == 0 ? first : c->step(open_field());  // the obstacle is gone at once
            if (d.behaviour != B::CollisionAvoidance) break;
            ++turning;
            EXPECT_EQ(d.command.forward_mps, 0.0);
            const double rate_dps = d.command.turn_radps * 180 / kPi;
            EXPECT_LT(rate_dps * side, 0.0);  // away from the obstacle
            EXPECT_GE(std::abs(rate_dps), 20.0 - 1e-9);
            EXPECT_LE(std::abs(rate_dps), 40.0 + 1e-9);
        }
        EXPECT_EQ(turning, 15);
        EXPECT_EQ(c->step(open_field()).behaviour, B::RandomWalk);
    }
}

TEST(VisualServo, SteersTowardTheBlobsSide) {
    auto c = make("standard");
    EXPECT_GT(c->step(with_puck(PuckColour::Red, 0.8, 0.3)).command.turn_radps, 0.0);
    EXPECT_LT(c->step(with_puck(PuckColour::Red, 0.8, -0.3)).command.turn_radps, 0.0);
    EXPECT_GT(c->last().command.forward_mps, 0.0);
}

TEST(VisualServo, PucksBeyondDetectRangeAreNotDetected) {
    auto c = make("standard");
    EXPECT_EQ(c->step(with_puck(PuckColour::Red, 1.3)).behaviour, B::RandomWalk);
}

TEST(Homing, PointsAtHome) {
    auto c = make("standard");
    Readings carrying = open_field();
    carrying.gripper = {false, true, false, true, true, 1};
    // Facing +x (away from home at x < 1): turns on the spot toward it.
    const Decision& away = c->step(carrying);
    ASSERT_EQ(away.behaviour, B::Homing);
    EXPECT_NE(away.command.turn_radps, 0.0);
    EXPECT_EQ(away.command.forward_mps, 0.0);
    // Facing home: drives straight at it.
    carrying.gps.heading_rad = kPi;
    const Decision& toward = c->step(carrying);
    EXPECT_NEAR(toward.command.turn_radps, 0.0, 1e-9);
    EXPECT_GT(toward.command.forward_mps, 0.25);
    // A little off to the right of home's direction: turns left (CCW) toward it.
    carrying.gps.heading_rad = kPi - 0.3;
    EXPECT_GT(c->step(carrying).command.turn_radps, 0.0);
}

TEST(GraspAndDrop, RunToTheirEndAndCloseThenLift) {
    auto c = make("standard");
    Readings r = with_puck(PuckColour::Green, 0.2);
    r.gripper = {true, false, true, false, true, 0};  // open, down, beam on
    EXPECT_EQ(c->step(r).behaviour, B::GraspPuck);
    EXPECT_EQ(c->last().command.gripper, GripperCommand::Close);
    r.gripper = {false, false, true, false, true, 0};  // paddles moving
    r.laser.ranges_m[90] = 0.3f;                        // an obstacle appears: the grasp goes on
    EXPECT_EQ(c->step(r).behaviour, B::GraspPuck);
    EXPECT_EQ(c->last().network_row, -1);
    r.gripper = {false, true, true, false, true, 1};  // closed: now lift
    EXPECT_EQ(c->step(r).command.gripper, GripperCommand::Lift);
}

TEST(DropPuck, BacksOffAndTurnsAwayAfterOpening) {
    ControllerParams p;
    auto c = make("standard", p);
    Readings r = open_field();
    r.gps.x_m = 0.5;  // inside home
    r.gripper = {false, true, false, true, true, 1};
    EXPECT_EQ(c->step(r).behaviour, B::DropPuck);
    EXPECT_EQ(c->last().command.gripper, GripperCommand::Lower);
    r.gripper = {false, true, true, false, true, 1};
    EXPECT_EQ(c->step(r).command.gripper, GripperCommand::Open);
    r.gripper = {true, false, true, false, false, 0};
    int back = 0, turn = 0;
    for (int k = 0; k < 40 && c->step(r).behaviour == B::DropPuck; ++k) {
        back += c->last().command.forward_mps < 0;
        turn += c->last().command.turn_radps != 0;
    }
    EXPECT_EQ(back, p.drop_puck.back_off_steps);
    EXPECT_EQ(turn, p.drop_puck.turn_away_steps);
}
