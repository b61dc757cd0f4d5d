#include "algorithms.hpp"

#include <stdexcept>

namespace troupe::client {

namespace {

using B = Behaviour;

// troupe's rows, first: they cover what the study's tables leave undefined
// (the study's Grasping = 0 / Beam = 0 rows presume an open, lowered gripper).
void add_uncovered_rows(BehaviourNetwork& n, const std::string& rest) {
    n.rows.push_back(row("0X10XX" + rest, B::DropPuck, false,
                         "closed and raised with nothing between the paddles (the puck was taken): open again"));
    n.rows.push_back(row("0X00X0" + rest, B::DropPuck, false,
                         "gripper left part-way and empty (e.g. after a restart): open and lower it again"));
}

BehaviourNetwork build_standard() {
    BehaviourNetwork n{"standard", base_columns(), {}};
    add_uncovered_rows(n, "");
    //            obstacle puck grasping beam home idle
    n.rows.push_back(row("0 1 0 0 X X", B::VisualServo, true));
    n.rows.push_back(row("0 X 0 1 X X", B::GraspPuck, true));
    n.rows.push_back(row("0 X 1 1 0 X", B::Homing, true));
    n.rows.push_back(row("0 X 1 1 1 X", B::DropPuck, true));
    n.rows.push_back(row("1 X X X X X", B::CollisionAvoidance, true));
    n.rows.push_back(row("0 0 0 0 X X", B::RandomWalk, true));
    return n;
}

BehaviourNetwork build_timer() {
    BehaviourNetwork n{"timer", base_columns(), {}};
    n.columns.push_back("timer_ready");  // Timer >= Alarm(Det)
    add_uncovered_rows(n, "X");
    // Without this row a robot that ignores a puck would still grasp it once
    // its random walk pushed it between the paddles, and the timer would gate
    // nothing; the puck it must ignore is turned away from instead.
    n.rows.push_back(row("0 1 0 1 X 1 0", B::CollisionAvoidance, false,
                         "Timer < Alarm(Det) with that puck between the open paddles: turn away, do not grasp"));
    //            obstacle puck grasping beam home idle timer_ready
    n.rows.push_back(row("0 1 0 0 X X 1", B::VisualServo, true, "Timer >= Alarm(Det): Timer := Alarm(Det)"));
    n.rows.push_back(row("0 1 0 0 X X 0", B::RandomWalk, true, "Timer < Alarm(Det): the puck is ignored"));
    n.rows.push_back(row("0 X 0 1 X X X", B::GraspPuck, true));
    n.rows.push_back(row("0 X 1 1 0 X X", B::Homing, true));
    n.rows.push_back(row("0 X 1 1 1 X X", B::DropPuck, true));
    n.rows.push_back(row("1 X X X X X X", B::CollisionAvoidance, true));
    n.rows.push_back(row("0 0 0 0 X X X", B::RandomWalk, true));
    return n;
}

BehaviourNetwork build_probabilistic() {
    BehaviourNetwork n{"probabilistic", base_columns(), {}};
    n.columns.push_back("ignore");  // Ignore <= PIgnore(Det)
    n.columns.push_back("drop");    // Drop <= PDrop(carried)
    add_uncovered_rows(n, "XX");
    //            obstacle puck grasping beam home idle ignore drop
    n.rows.push_back(row("0 1 0 0 X X 0 X", B::VisualServo, true, "Ignore > PIgnore(Det)"));
    n.rows.push_back(row("0 1 0 0 X X 1 X", B::RandomWalk, true, "Ignore <= PIgnore(Det): the puck is ignored"));
    n.rows.push_back(row("0 X 0 1 X X X X", B::GraspPuck, true));
    n.rows.push_back(row("0 X 1 1 0 X X 0", B::Homing, true, "Drop > PDrop"));
    n.rows.push_back(row("0 X 1 1 0 X X 1", B::DropPuck, true, "Drop <= PDrop: dropped outside home"));
    n.rows.push_back(row("0 X 1 1 1 X X X", B::DropPuck, true));
    n.rows.push_back(row("1 X X X X X X X", B::CollisionAvoidance, true));
    n.rows.push_back(row("0 0 0 0 X X X X", B::RandomWalk, true));
    return n;
}

int idx(PuckColour c) { return static_cast<int>(c); }

class Standard final : public Algorithm {
public:
    std::string name() const override { return "standard"; }
    const BehaviourNetwork& network() const override { return standard_network(); }
};

// SPEC 5.2: a per-robot Timer, +1 every step; a puck of type Det is pursued
// only when Timer >= Alarm(Det), and pursuing it sets Timer back to Alarm(Det).
class TimerBased final : public Algorithm {
public:
    explicit TimerBased(const TimerParams& p) : p_(p) {}
    std::string name() const override { return "timer"; }
    const BehaviourNetwork& network() const override { return timer_network(); }
    std::vector<bool> column_values(const Conditions& c, std::optional<PuckColour> carried) const override {
        std::vector<bool> v = Algorithm::column_values(c, carried);
        v.push_back(c.det && timer_ >= p_.alarm_steps[static_cast<std::size_t>(idx(*c.det))]);
        return v;
    }
    void on_selected(int r, const Conditions& c) override {
        if (network().rows[static_cast<std::size_t>(r)].behaviour == Behaviour::VisualServo && c.det)
            timer_ = p_.alarm_steps[static_cast<std::size_t>(idx(*c.det))];
    }
    void end_step() override { ++timer_; }
    long timer() const override { return timer_; }

private:
    TimerParams p_;
    long timer_ = 0;
};

// SPEC 5.3: two draws every step; a detected puck is ignored when
// Ignore <= PIgnore(Det), and a carried puck dropped outside home when Drop <= PDrop.
class Probabilistic final : public Algorithm {
public:
    explicit Probabilistic(const ProbabilisticParams& p) : p_(p) {}
    std::string name() const override { return "probabilistic"; }
    const BehaviourNetwork& network() const override { return probabilistic_network(); }
    void begin_step(Stream& random) override {
        // In (0, 1], so that a probability of 0 never holds and 1 always does.
        ignore_ = 1.0 - random.uniform01();
        drop_ = 1.0 - random.uniform01();
    }
    std::vector<bool> column_values(const Conditions& c, std::optional<PuckColour> carried) const override {
        std::vector<bool> v = Algorithm::column_values(c, carried);
        v.push_back(c.det && ignore_ <= p_.p_ignore[static_cast<std::size_t>(idx(*c.det))]);
        v.push_back(carried && drop_ <= p_.p_drop[static_cast<std::size_t>(idx(*carried))]);
        return v;
    }
    double ignore_draw() const override { return ignore_; }
    double drop_draw() const override { return drop_; }

private:
    ProbabilisticParams p_;
    double ignore_ = 1.0, drop_ = 1.0;
};

}  // namespace

std::vector<std::string> base_columns() { return {"obstacle", "puck", "grasping", "beam", "home", "gripper_idle"}; }

std::vector<bool> Algorithm::column_values(const Conditions& c, std::optional<PuckColour>) const {
    return {c.obstacle, c.puck, c.grasping, c.break_beam, c.inside_home, c.gripper_idle};
}

const BehaviourNetwork& standard_network() {
    static const BehaviourNetwork n = build_standard();
    return n;
}
const BehaviourNetwork& timer_network() {
    static const BehaviourNetwork n = build_timer();
    return n;
}
const BehaviourNetwork& probabilistic_network() {
    static const BehaviourNetwork n = build_probabilistic();
    return n;
}

std::vector<std::string> algorithm_names() { return {"standard", "timer", "probabilistic"}; }

std::unique_ptr<Algorithm> make_algorithm(const std::string& name, const ControllerParams& params) {
    if (name == "standard") return std::make_unique<Standard>();
    if (name == "timer") return std::make_unique<TimerBased>(params.timer);
    if (name == "probabilistic") return std::make_unique<Probabilistic>(params.probabilistic);
    throw std::invalid_argument("unknown algorithm '" + name + "' (expected standard, timer or probabilistic)");
}

}  // namespace troupe::client
