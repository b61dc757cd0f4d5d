// Response-threshold foraging: Bonabeau, Theraulaz and Deneubourg's fixed
// response-threshold model of task allocation (Proc. R. Soc. Lond. B 263,
// 1996), with the three colours as the three tasks, read so that each robot
// needs only what it knows itself (SPEC 1: no communication, no global view).
//
// Each robot holds a stimulus s_c and a threshold θ_c per colour. When a puck
// of colour c comes into view while the gripper is open and lowered (an
// encounter), the robot draws once and takes (pursues) it with probability
//     T(s_c, θ_c) = s_c^n / (s_c^n + θ_c^n)      (θ_c = 0: always)
// and otherwise ignores it (Random Walk, or turning away when it is already
// between the paddles) until it loses sight of it. One draw per encounter,
// not per step: a per-step draw over the many steps a puck stays in view
// would take nearly every puck whatever T says.
//
// The model's stimulus is the demand for a task: it grows by δ per step and
// falls by α for the work done on it, s ← s + δ − α·N_active/N. A robot knows
// no N and no other robot's work, so it counts the one colony it sees, itself:
// every step s_c grows by δ (that colour's pucks have stayed out one more
// step, as far as it knows), and falls by α in each step it carries a puck of
// colour c (its own work on c); s_c ≥ 0. With δ = 1 the stimulus counts steps,
// and thresholds ordered red < green < blue make each colour's turn come later
// in a robot's life, as the study's Timer alarms do, but gradually and with
// the robots that did a colour's work wanting it less. Each robot's thresholds
// are its own: θ_c × (1 + spread × (2u − 1)), u uniform in [0, 1) from the
// robot's stream at its first step (the model's differing individuals).
//
// Reports its three stimuli, its three thresholds, and the probability and
// draw of its last encounter (-1 before the first).
#include "algorithms.hpp"

#include <algorithm>
#include <cmath>

namespace troupe::client {

namespace {

using B = Behaviour;

const ParamKey kKeys[] = {
    TROUPE_ALGORITHM_KEY("response_threshold.threshold.red", "", 0, 1e7, false, 0,
                         "θ(red), stimulus units (steps at rate 1): 0, red is always taken (SPEC's Alarm(red))"),
    TROUPE_ALGORITHM_KEY("response_threshold.threshold.green", "", 0, 1e7, false, 750,
                         "θ(green): T = 1/2 when the stimulus reaches it (the study's Alarm(green), 750 steps)"),
    TROUPE_ALGORITHM_KEY("response_threshold.threshold.blue", "", 0, 1e7, false, 1500,
                         "θ(blue) (the study's Alarm(blue), 1500 steps)"),
    TROUPE_ALGORITHM_KEY("response_threshold.steepness", "", 1, 20, false, 2, "n in s^n / (s^n + θ^n) (the model's n = 2)"),
    TROUPE_ALGORITHM_KEY("response_threshold.stimulus_rate_per_step", "1/step", 0, 1e4, false, 1,
                         "δ: every colour's stimulus grows this much each step (the model's δ = 1)"),
    TROUPE_ALGORITHM_KEY("response_threshold.work_relief_per_step", "1/step", 0, 1e4, false, 3,
                         "α: a colour's stimulus falls this much each step the robot carries a puck of it (the model's α = 3)"),
    TROUPE_ALGORITHM_KEY("response_threshold.threshold_spread", "", 0, 0.99, false, 0.2,
                         "each robot's θ is the key's × (1 ± this), drawn once from its stream"),
};
constexpr std::string_view kValues[] = {"stimulus.red",    "stimulus.green",  "stimulus.blue", "threshold.red",
                                        "threshold.green", "threshold.blue", "p_take",        "take_draw"};

const BehaviourNetwork& network() {
    static const BehaviourNetwork n = [] {
        BehaviourNetwork net{"response_threshold", base_columns(), {}};
        net.columns.push_back("take");  // this encounter's draw <= T(s_Det, θ_Det)
        add_uncovered_rows(net, "X");
        // As in the Timer network: a puck the robot declined that is pushed
        // between its open paddles is turned away from, not grasped.
        net.rows.push_back(row("0 1 0 1 X 1 0", B::CollisionAvoidance, false,
                               "a declined puck between the open paddles: turn away, do not grasp"));
        //                   obstacle puck grasping beam home idle take
        net.rows.push_back(row("0 1 0 0 X X 1", B::VisualServo, false, "draw <= T(s_Det, θ_Det): the puck is taken"));
        net.rows.push_back(row("0 1 0 0 X X 0", B::RandomWalk, false, "draw > T(s_Det, θ_Det): the puck is ignored"));
        net.rows.push_back(row("0 X 0 1 X X X", B::GraspPuck, false));
        net.rows.push_back(row("0 X 1 1 0 X X", B::Homing, false));
        net.rows.push_back(row("0 X 1 1 1 X X", B::DropPuck, false));
        net.rows.push_back(row("1 X X X X X X", B::CollisionAvoidance, false));
        net.rows.push_back(row("0 0 0 0 X X X", B::RandomWalk, false));
        return net;
    }();
    return n;
}

std::unique_ptr<Algorithm> make(const ControllerParams& p);

}  // namespace

const AlgorithmDef& response_threshold_algorithm();
const AlgorithmDef& response_threshold_algorithm() {
    static const AlgorithmDef def{"response_threshold", "Response-threshold",
                                  "a puck met is taken with probability s^n/(s^n+θ^n) of the robot's own stimulus and threshold for its "
                                  "colour (Bonabeau et al.'s fixed-threshold model)",
                                  kKeys, kValues, network, make};
    return def;
}

namespace {

// T(s, θ) = s^n / (s^n + θ^n); a threshold of 0 always responds.
double response_probability(double stimulus, double threshold, double steepness) {
    if (threshold <= 0.0) return 1.0;
    if (stimulus <= 0.0) return 0.0;
    // As (θ/s)^n, which neither overflows nor loses a small s against a large θ.
    return 1.0 / (1.0 + std::pow(threshold / stimulus, steepness));
}

class ResponseThreshold final : public Algorithm {
public:
    explicit ResponseThreshold(const ControllerParams& p)
        : Algorithm(response_threshold_algorithm()),
          mean_threshold_{kKeys[0].get(p), kKeys[1].get(p), kKeys[2].get(p)},
          steepness_(kKeys[3].get(p)),
          rate_(kKeys[4].get(p)),
          relief_(kKeys[5].get(p)),
          spread_(kKeys[6].get(p)),
          threshold_{mean_threshold_[0], mean_threshold_[1], mean_threshold_[2]} {}

    void begin_step(Stream& random, const Conditions& c) override {
        if (!drawn_thresholds_) {
            for (int k = 0; k < kPuckColours; ++k)
                threshold_[k] = mean_threshold_[k] * (1.0 + spread_ * (2.0 * random.uniform01() - 1.0));
            drawn_thresholds_ = true;
        }
        // An encounter: a puck of a colour not decided on comes into view while the robot could take it.
        const bool could_take = c.det && c.gripper_idle;
        if (!could_take) {
            decided_.reset();
            return;
        }
        if (decided_ == c.det) return;
        decided_ = c.det;
        const auto k = static_cast<std::size_t>(*c.det);
        p_take_ = response_probability(stimulus_[k], threshold_[k], steepness_);
        take_draw_ = 1.0 - random.uniform01();  // (0, 1]: T = 0 never takes, T = 1 always does
        take_ = take_draw_ <= p_take_;
    }
    std::vector<bool> column_values(const Conditions& c, std::optional<PuckColour> carried) const override {
        std::vector<bool> v = Algorithm::column_values(c, carried);
        v.push_back(c.det && decided_ == c.det && take_);
        return v;
    }
    void end_step(std::optional<PuckColour> carried) override {
        for (int k = 0; k < kPuckColours; ++k) {
            double s = stimulus_[k] + rate_;
            if (carried && static_cast<int>(*carried) == k) s -= relief_;
            stimulus_[k] = std::max(0.0, s);
        }
    }
    void report(std::span<double> out) const override {
        for (std::size_t k = 0; k < 3; ++k) {
            out[k] = stimulus_[k];
            out[3 + k] = threshold_[k];
        }
        out[6] = p_take_;
        out[7] = take_draw_;
    }

private:
    double mean_threshold_[3];
    double steepness_, rate_, relief_, spread_;
    bool drawn_thresholds_ = false;
    double threshold_[3];  // this robot's own: the keys' until its first step draws them
    double stimulus_[3] = {0, 0, 0};
    std::optional<PuckColour> decided_;  // the colour of the puck in view this robot has decided on
    bool take_ = false;
    double p_take_ = -1.0, take_draw_ = -1.0;
};

std::unique_ptr<Algorithm> make(const ControllerParams& p) { return std::make_unique<ResponseThreshold>(p); }

}  // namespace

}  // namespace troupe::client
