// Timer-based foraging (SPEC 5.2): a per-robot Timer, +1 every step; a puck of
// type Det is pursued only when Timer >= Alarm(Det), and pursuing it sets Timer
// back to Alarm(Det). Reports the Timer after this step's rule.
#include "algorithms.hpp"

namespace troupe::client {

namespace {

using B = Behaviour;

const ParamKey kKeys[] = {
    TROUPE_ALGORITHM_KEY("timer.alarm_steps.red", "steps", 0, 1e7, true, 0, "Alarm(red) (SPEC: 0)"),
    TROUPE_ALGORITHM_KEY("timer.alarm_steps.green", "steps", 0, 1e7, true, 750, "Alarm(green) (SPEC: 750)"),
    TROUPE_ALGORITHM_KEY("timer.alarm_steps.blue", "steps", 0, 1e7, true, 1500, "Alarm(blue) (SPEC: 1500)"),
};
constexpr std::string_view kValues[] = {"timer_steps"};

const BehaviourNetwork& network() {
    static const BehaviourNetwork n = [] {
        BehaviourNetwork net{"timer", base_columns(), {}};
        net.columns.push_back("timer_ready");  // Timer >= Alarm(Det)
        add_uncovered_rows(net, "X");
        // Without this row a robot that ignores a puck would still grasp it once
        // its random walk pushed it between the paddles, and the timer would gate
        // nothing; the puck it must ignore is turned away from instead.
        net.rows.push_back(row("0 1 0 1 X 1 0", B::CollisionAvoidance, false,
                               "Timer < Alarm(Det) with that puck between the open paddles: turn away, do not grasp"));
        //                   obstacle puck grasping beam home idle timer_ready
        net.rows.push_back(row("0 1 0 0 X X 1", B::VisualServo, true, "Timer >= Alarm(Det): Timer := Alarm(Det)"));
        net.rows.push_back(row("0 1 0 0 X X 0", B::RandomWalk, true, "Timer < Alarm(Det): the puck is ignored"));
        net.rows.push_back(row("0 X 0 1 X X X", B::GraspPuck, true));
        net.rows.push_back(row("0 X 1 1 0 X X", B::Homing, true));
        net.rows.push_back(row("0 X 1 1 1 X X", B::DropPuck, true));
        net.rows.push_back(row("1 X X X X X X", B::CollisionAvoidance, true));
        net.rows.push_back(row("0 0 0 0 X X X", B::RandomWalk, true));
        return net;
    }();
    return n;
}

std::unique_ptr<Algorithm> make(const ControllerParams& p);

}  // namespace

const AlgorithmDef& timer_algorithm();
const AlgorithmDef& timer_algorithm() {
    static const AlgorithmDef def{"timer", "Timer-based", "a colour is pursued once the robot's own Timer reaches its alarm (SPEC 5.2)",
                                  kKeys, kValues, network, make};
    return def;
}

namespace {

class TimerBased final : public Algorithm {
public:
    explicit TimerBased(const ControllerParams& p)
        : Algorithm(timer_algorithm()),
          alarm_steps_{static_cast<long>(kKeys[0].get(p)), static_cast<long>(kKeys[1].get(p)), static_cast<long>(kKeys[2].get(p))} {}
    std::vector<bool> column_values(const Conditions& c, std::optional<PuckColour> carried) const override {
        std::vector<bool> v = Algorithm::column_values(c, carried);
        v.push_back(c.det && timer_ >= alarm(*c.det));
        return v;
    }
    void on_selected(int r, const Conditions& c) override {
        if (network().rows[static_cast<std::size_t>(r)].behaviour == Behaviour::VisualServo && c.det) timer_ = alarm(*c.det);
    }
    void end_step(std::optional<PuckColour>) override { ++timer_; }
    void report(std::span<double> out) const override { out[0] = static_cast<double>(timer_); }

private:
    long alarm(PuckColour c) const { return alarm_steps_[static_cast<std::size_t>(c)]; }
    long alarm_steps_[3];
    long timer_ = 0;
};

std::unique_ptr<Algorithm> make(const ControllerParams& p) { return std::make_unique<TimerBased>(p); }

}  // namespace

}  // namespace troupe::client
