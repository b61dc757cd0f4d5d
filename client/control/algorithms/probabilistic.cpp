// Probabilistic foraging (SPEC 5.3): two draws every step; a detected puck is
// ignored when Ignore <= PIgnore(Det), and a carried puck dropped outside home
// when Drop <= PDrop(carried). Reports this step's two draws.
#include "algorithms.hpp"

namespace troupe::client {

namespace {

using B = Behaviour;

const ParamKey kKeys[] = {
    TROUPE_ALGORITHM_KEY("probabilistic.p_ignore.red", "", 0.0, 1.0, false, 0.0, "PIgnore(red) (SPEC: 0)"),
    TROUPE_ALGORITHM_KEY("probabilistic.p_ignore.green", "", 0.0, 1.0, false, 0.065, "PIgnore(green) (SPEC: 0.065)"),
    TROUPE_ALGORITHM_KEY("probabilistic.p_ignore.blue", "", 0.0, 1.0, false, 0.12, "PIgnore(blue) (SPEC: 0.12)"),
    TROUPE_ALGORITHM_KEY("probabilistic.p_drop.red", "", 0.0, 1.0, false, 0.0, "PDrop(red) (SPEC: 0)"),
    TROUPE_ALGORITHM_KEY("probabilistic.p_drop.green", "", 0.0, 1.0, false, 0.065, "PDrop(green) (SPEC: 0.065)"),
    TROUPE_ALGORITHM_KEY("probabilistic.p_drop.blue", "", 0.0, 1.0, false, 0.12, "PDrop(blue) (SPEC: 0.12)"),
};
constexpr std::string_view kValues[] = {"ignore_draw", "drop_draw"};

const BehaviourNetwork& network() {
    static const BehaviourNetwork n = [] {
        BehaviourNetwork net{"probabilistic", base_columns(), {}};
        net.columns.push_back("ignore");  // Ignore <= PIgnore(Det)
        net.columns.push_back("drop");    // Drop <= PDrop(carried)
        add_uncovered_rows(net, "XX");
        //                   obstacle puck grasping beam home idle ignore drop
        net.rows.push_back(row("0 1 0 0 X X 0 X", B::VisualServo, true, "Ignore > PIgnore(Det)"));
        net.rows.push_back(row("0 1 0 0 X X 1 X", B::RandomWalk, true, "Ignore <= PIgnore(Det): the puck is ignored"));
        net.rows.push_back(row("0 X 0 1 X X X X", B::GraspPuck, true));
        net.rows.push_back(row("0 X 1 1 0 X X 0", B::Homing, true, "Drop > PDrop"));
        net.rows.push_back(row("0 X 1 1 0 X X 1", B::DropPuck, true, "Drop <= PDrop: dropped outside home"));
        net.rows.push_back(row("0 X 1 1 1 X X X", B::DropPuck, true));
        net.rows.push_back(row("1 X X X X X X X", B::CollisionAvoidance, true));
        net.rows.push_back(row("0 0 0 0 X X X X", B::RandomWalk, true));
        return net;
    }();
    return n;
}

std::unique_ptr<Algorithm> make(const ControllerParams& p);

}  // namespace

const AlgorithmDef& probabilistic_algorithm();
const AlgorithmDef& probabilistic_algorithm() {
    static const AlgorithmDef def{"probabilistic", "Probabilistic",
                                  "a detected puck is ignored, and a carried one dropped, with per-colour probabilities (SPEC 5.3)",
                                  kKeys, kValues, network, make};
    return def;
}

namespace {

class Probabilistic final : public Algorithm {
public:
    explicit Probabilistic(const ControllerParams& p)
        : Algorithm(probabilistic_algorithm()),
          p_ignore_{kKeys[0].get(p), kKeys[1].get(p), kKeys[2].get(p)},
          p_drop_{kKeys[3].get(p), kKeys[4].get(p), kKeys[5].get(p)} {}
    void begin_step(Stream& random, const Conditions&) override {
        // In (0, 1], so that a probability of 0 never holds and 1 always does.
        ignore_ = 1.0 - random.uniform01();
        drop_ = 1.0 - random.uniform01();
    }
    std::vector<bool> column_values(const Conditions& c, std::optional<PuckColour> carried) const override {
        std::vector<bool> v = Algorithm::column_values(c, carried);
        v.push_back(c.det && ignore_ <= p_ignore_[static_cast<std::size_t>(*c.det)]);
        v.push_back(carried && drop_ <= p_drop_[static_cast<std::size_t>(*carried)]);
        return v;
    }
    void report(std::span<double> out) const override {
        out[0] = ignore_;
        out[1] = drop_;
    }

private:
    double p_ignore_[3], p_drop_[3];
    double ignore_ = 1.0, drop_ = 1.0;
};

std::unique_ptr<Algorithm> make(const ControllerParams& p) { return std::make_unique<Probabilistic>(p); }

}  // namespace

}  // namespace troupe::client
