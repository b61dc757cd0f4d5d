// The table of algorithms (names, keys, reported values, the error for an
// unknown name) and the response-threshold algorithm's probability and
// stimulus, step by step from hand-made readings with fixed seeds.
#include "algorithms.hpp"
#include "controller.hpp"
#include "param_keys.hpp"
#include "state_message.hpp"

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

Readings with_puck(PuckColour c, double range_m = 0.8) {
    Readings r = open_field();
    r.blobs.push_back({c, range_m, 0.0, 100, 160});
    return r;
}

std::unique_ptr<Controller> make(const std::string& algorithm, const ControllerParams& p = {}, std::uint64_t seed = 1,
                                 const std::string& robot = "robot0") {
    return std::make_unique<Controller>(robot, make_algorithm(algorithm, p), p, kHome, seed);
}

double value(const Controller& c, std::string_view name) {
    const auto& names = c.algorithm().definition().values;
    std::vector<double> v(names.size());
    c.algorithm().report(v);
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return v[i];
    ADD_FAILURE() << c.algorithm().name() << " reports no " << name;
    return std::nan("");
}

ControllerParams with(std::initializer_list<std::pair<const char*, double>> settings) {
    ControllerParams p;
    for (const auto& [key, v] : settings) {
        const ParamKey* k = find_param_key(key);
        EXPECT_NE(k, nullptr) << key;
        if (k) k->set(p, v);
    }
    return p;
}

// T(s, θ) = s^2 / (s^2 + θ^2), written out as the model has it.
double model_t(double s, double theta) { return s * s / (s * s + theta * theta); }

}  // namespace

TEST(AlgorithmTable, ListsTheFourAlgorithmsInItsOrder) {
    EXPECT_EQ(algorithm_names(), (std::vector<std::string>{"standard", "timer", "probabilistic", "response_threshold"}));
    for (const AlgorithmDef* a : algorithm_table()) {
        SCOPED_TRACE(a->name);
        EXPECT_EQ(find_algorithm(a->name), a);
        EXPECT_FALSE(a->title.empty());
        EXPECT_FALSE(a->summary.empty());
        EXPECT_EQ(a->network().name, a->name);
        EXPECT_EQ(make_algorithm(std::string(a->name), {})->name(), a->name);
    }
    EXPECT_EQ(find_algorithm("no_such"), nullptr);
}

TEST(AlgorithmTable, AnUnknownNameIsAnErrorThatListsTheNames) {
    try {
        make_algorithm("greedy", {});
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "unknown algorithm 'greedy' (expected standard, timer, probabilistic or response_threshold)");
    }
}

TEST(AlgorithmTable, EveryKeyLivesUnderItsAlgorithmsNameAndAParameterFileSetsIt) {
    std::set<std::string_view> seen;
    for (const AlgorithmDef* a : algorithm_table()) {
        for (const ParamKey& k : a->keys) {
            SCOPED_TRACE(k.path);
            EXPECT_EQ(k.path.substr(0, a->name.size() + 1), std::string(a->name) + ".");
            EXPECT_TRUE(seen.insert(k.path).second) << "listed twice";
            ASSERT_NE(find_param_key(k.path), nullptr);
            // key a.b.c as the file's nested mapping a: {b: {c: V}}, with V inside the key's range.
            const double v = k.integer ? std::floor((k.min + std::min(k.max, k.min + 10)) / 2) : (k.min + k.max) / 2;
            std::string yaml = std::string(k.path), tail;
            for (std::size_t dot; (dot = yaml.find('.')) != std::string::npos;) {
                tail += "}";
                yaml.replace(dot, 1, ": {");
            }
            yaml += ": " + troupe::number_text_exact(v) + tail + "\n";
            const ControllerParams p = load_params_text(yaml, "p.yaml");
            EXPECT_EQ(k.get(p), v) << yaml;
            EXPECT_NE(k.get(ControllerParams{}), v) << "the default differs from the value set";
        }
    }
    EXPECT_TRUE(find_algorithm("standard")->keys.empty());
    // The keys experiment and parameter files already use, with their defaults.
    const ControllerParams d;
    for (const auto& [key, v] : {std::pair{"timer.alarm_steps.red", 0.0}, std::pair{"timer.alarm_steps.green", 750.0},
                                 std::pair{"timer.alarm_steps.blue", 1500.0}, std::pair{"probabilistic.p_ignore.green", 0.065},
                                 std::pair{"probabilistic.p_drop.blue", 0.12}})
        EXPECT_EQ(find_param_key(key)->get(d), v) << key;
    try {
        load_params_text("response_threshold: {threshold: {pink: 3}}\n", "p.yaml");
        FAIL() << "no error";
    } catch (const ParamsFileError& e) {
        EXPECT_NE(std::string(e.what()).find("response_threshold.threshold.pink: unknown key (expected one of: red, green, blue)"),
                  std::string::npos)
            << e.what();
    }
}

TEST(AlgorithmTable, EachAlgorithmReportsItsNamedValuesInRobotState) {
    for (const AlgorithmDef* a : algorithm_table()) {
        SCOPED_TRACE(a->name);
        auto c = make(std::string(a->name));
        c->step(with_puck(PuckColour::Green));
        troupe_lcm::robot_state_t st{};
        encode_state(*c, {}, st);
        EXPECT_EQ(st.algorithm, a->name);
        EXPECT_EQ(st.values_count, static_cast<std::int32_t>(a->values.size()));
        ASSERT_EQ(st.value_names.size(), a->values.size());
        ASSERT_EQ(st.values.size(), a->values.size());
        for (std::size_t i = 0; i < a->values.size(); ++i) EXPECT_EQ(st.value_names[i], a->values[i]);
    }
    auto t = make("timer");
    for (int k = 0; k < 3; ++k) t->step(open_field());
    troupe_lcm::robot_state_t st{};
    encode_state(*t, {}, st);
    EXPECT_EQ(st.value_names, (std::vector<std::string>{"timer_steps"}));
    EXPECT_EQ(st.values, (std::vector<double>{3.0}));
}

TEST(AlgorithmTable, TheTextListsEveryAlgorithmWithItsKeysAndDefaults) {
    const std::string text = algorithms_text();
    for (const AlgorithmDef* a : algorithm_table()) {
        EXPECT_NE(text.find(std::string(a->name) + " (" + std::string(a->title) + ")"), std::string::npos) << a->name;
        for (const ParamKey& k : a->keys) EXPECT_NE(text.find(std::string(k.path) + " = "), std::string::npos) << k.path;
    }
    EXPECT_NE(text.find("timer.alarm_steps.green = 750"), std::string::npos);
    EXPECT_NE(text.find("response_threshold.threshold.blue = 1500"), std::string::npos);
}

// With one threshold for every robot (spread 0), the stimulus counts steps and
// the take probability of an encounter is the model's T(s, θ).
TEST(ResponseThreshold, AnEncountersProbabilityIsTheModelsTOfTheStimulus) {
    const ControllerParams p = with({{"response_threshold.threshold_spread", 0.0}});
    for (const int steps : {0, 1, 300, 750, 2000}) {
        SCOPED_TRACE(steps);
        auto c = make("response_threshold", p, 4);
        for (int k = 0; k < steps; ++k) c->step(open_field());
        EXPECT_EQ(value(*c, "stimulus.green"), steps);
        EXPECT_EQ(value(*c, "stimulus.blue"), steps);
        EXPECT_EQ(value(*c, "threshold.green"), 750);
        c->step(with_puck(PuckColour::Green));
        EXPECT_NEAR(value(*c, "p_take"), steps == 0 ? 0.0 : model_t(steps, 750), 1e-12);
        const bool take = value(*c, "take_draw") <= value(*c, "p_take");
        EXPECT_EQ(c->last().behaviour, take ? B::VisualServo : B::RandomWalk);
        if (steps == 0) {
            EXPECT_EQ(c->last().behaviour, B::RandomWalk) << "no stimulus, no response";
        }
        if (steps == 750) {
            EXPECT_DOUBLE_EQ(value(*c, "p_take"), 0.5) << "T = 1/2 at s = θ";
        }
    }
    // θ(red) = 0: red is always taken, from the first step.
    auto c = make("response_threshold", p, 4);
    EXPECT_EQ(c->step(with_puck(PuckColour::Red)).behaviour, B::VisualServo);
    EXPECT_EQ(value(*c, "p_take"), 1.0);
}

TEST(ResponseThreshold, TheStimulusGrowsEveryStepAndFallsInEachStepOfCarryingThatColour) {
    const ControllerParams p = with({{"response_threshold.stimulus_rate_per_step", 2.0}, {"response_threshold.work_relief_per_step", 5.0}});
    auto c = make("response_threshold", p, 7);
    for (int k = 0; k < 100; ++k) c->step(open_field());
    EXPECT_EQ(value(*c, "stimulus.red"), 200);
    // Grasp a green (the beam is on with it in view), then carry it.
    Readings grasping = with_puck(PuckColour::Green, 0.2);
    grasping.gripper = {false, false, true, false, true, 0};
    c->step(grasping);
    ASSERT_EQ(c->last().carried, PuckColour::Green);
    EXPECT_EQ(value(*c, "stimulus.green"), 200 + 2 - 5);
    Readings carrying = open_field();
    carrying.gripper = {false, true, false, true, true, 1};
    for (int k = 0; k < 10; ++k) c->step(carrying);
    EXPECT_EQ(value(*c, "stimulus.green"), 200 + 11 * (2 - 5));
    EXPECT_EQ(value(*c, "stimulus.red"), 200 + 11 * 2);
    EXPECT_EQ(value(*c, "stimulus.blue"), 200 + 11 * 2);
    // ...and it never goes below 0.
    for (int k = 0; k < 100; ++k) c->step(carrying);
    EXPECT_EQ(value(*c, "stimulus.green"), 0);
}

TEST(ResponseThreshold, OneDrawPerEncounterNotPerStep) {
    auto c = make("response_threshold", {}, 11);
    for (int k = 0; k < 700; ++k) c->step(open_field());
    c->step(with_puck(PuckColour::Blue));
    const double draw = value(*c, "take_draw"), p_take = value(*c, "p_take");
    ASSERT_GT(draw, 0.0);
    const B first = c->last().behaviour;
    for (int k = 0; k < 30; ++k) {
        c->step(with_puck(PuckColour::Blue));
        EXPECT_EQ(value(*c, "take_draw"), draw) << "the same encounter";
        EXPECT_EQ(value(*c, "p_take"), p_take);
    }
    if (first == B::RandomWalk) {
        EXPECT_NE(c->last().behaviour, B::VisualServo) << "a declined puck stays declined";
    }
    c->step(open_field());  // out of sight: the next sighting is a new encounter
    c->step(with_puck(PuckColour::Blue));
    EXPECT_NE(value(*c, "take_draw"), draw);
    EXPECT_GT(value(*c, "p_take"), p_take) << "the stimulus grew meanwhile";
}

TEST(ResponseThreshold, TakesAsOftenAsTSaysOverManyEncounters) {
    auto c = make("response_threshold", {}, 5);
    for (int k = 0; k < 500; ++k) c->step(open_field());
    int takes = 0;
    double expected = 0, variance = 0;
    const int n = 4000;
    for (int k = 0; k < n; ++k) {
        const Decision& d = c->step(with_puck(PuckColour::Green));
        const double t = value(*c, "p_take");
        takes += d.behaviour == B::VisualServo;
        expected += t;
        variance += t * (1 - t);
        c->step(open_field());
    }
    EXPECT_NEAR(takes, expected, 4 * std::sqrt(variance));
    EXPECT_GT(expected, 0.2 * n);  // the stimulus passed θ meanwhile: not all of them, not none
    EXPECT_LT(expected, 0.99 * n);
}

TEST(ResponseThreshold, EachRobotDrawsItsOwnThresholdsOnceAroundTheMean) {
    std::set<double> greens;
    for (const std::string robot : {"robot0", "robot1", "robot2", "robot3"}) {
        auto a = make("response_threshold", {}, 2007, robot), b = make("response_threshold", {}, 2007, robot);
        for (int k = 0; k < 50; ++k) {
            a->step(k % 7 ? open_field() : with_puck(PuckColour::Blue));
            b->step(k % 7 ? open_field() : with_puck(PuckColour::Blue));
        }
        for (const char* v : {"threshold.green", "threshold.blue", "stimulus.green", "take_draw", "p_take"})
            EXPECT_EQ(value(*a, v), value(*b, v)) << robot << " " << v << ": the same seed, the same robot";
        const double g = value(*a, "threshold.green"), bl = value(*a, "threshold.blue");
        EXPECT_GE(g, 750 * 0.8);
        EXPECT_LE(g, 750 * 1.2);
        EXPECT_GE(bl, 1500 * 0.8);
        EXPECT_LE(bl, 1500 * 1.2);
        EXPECT_EQ(value(*a, "threshold.red"), 0.0);
        greens.insert(g);
    }
    EXPECT_EQ(greens.size(), 4u) << "robots differ";
}

TEST(ResponseThresholdNetwork, ADeclinedPuckBetweenThePaddlesIsTurnedAwayFromNotGrasped) {
    const BehaviourNetwork& n = find_algorithm("response_threshold")->network();
    std::vector<bool> v(n.columns.size(), false);
    auto set = [&](const char* name, bool b) { v[static_cast<std::size_t>(n.column(name))] = b; };
    set("puck", true);
    set("gripper_idle", true);
    set("take", true);
    EXPECT_EQ(n.rows[static_cast<std::size_t>(select_row(n, v))].behaviour, B::VisualServo);
    set("take", false);
    EXPECT_EQ(n.rows[static_cast<std::size_t>(select_row(n, v))].behaviour, B::RandomWalk);
    set("beam", true);
    EXPECT_EQ(n.rows[static_cast<std::size_t>(select_row(n, v))].behaviour, B::CollisionAvoidance);
    set("take", true);
    EXPECT_EQ(n.rows[static_cast<std::size_t>(select_row(n, v))].behaviour, B::GraspPuck);
}
