// Standard foraging (SPEC 5.1), the baseline: it ignores colour, has no keys
// of its own and reports no values.
#include "algorithms.hpp"

namespace troupe::client {

namespace {

using B = Behaviour;

const BehaviourNetwork& network() {
    static const BehaviourNetwork n = [] {
        BehaviourNetwork net{"standard", base_columns(), {}};
        add_uncovered_rows(net, "");
        //                   obstacle puck grasping beam home idle
        net.rows.push_back(row("0 1 0 0 X X", B::VisualServo, true));
        net.rows.push_back(row("0 X 0 1 X X", B::GraspPuck, true));
        net.rows.push_back(row("0 X 1 1 0 X", B::Homing, true));
        net.rows.push_back(row("0 X 1 1 1 X", B::DropPuck, true));
        net.rows.push_back(row("1 X X X X X", B::CollisionAvoidance, true));
        net.rows.push_back(row("0 0 0 0 X X", B::RandomWalk, true));
        return net;
    }();
    return n;
}

std::unique_ptr<Algorithm> make(const ControllerParams&);

}  // namespace

const AlgorithmDef& standard_algorithm();
const AlgorithmDef& standard_algorithm() {
    static const AlgorithmDef def{"standard", "Standard", "foraging that ignores colour (SPEC 5.1)", {}, {}, network, make};
    return def;
}

namespace {

class Standard final : public Algorithm {
public:
    Standard() : Algorithm(standard_algorithm()) {}
};

std::unique_ptr<Algorithm> make(const ControllerParams&) { return std::make_unique<Standard>(); }

}  // namespace

}  // namespace troupe::client
