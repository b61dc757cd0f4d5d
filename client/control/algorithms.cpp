// The table of algorithms, and what every algorithm shares: the base columns,
// troupe's rows for the gripper states the study leaves undefined, and the
// look-ups that troupe-robot, the loader and the runner use.
#include "algorithms.hpp"

#include <stdexcept>

namespace troupe::client {

// THE TABLE: one row per algorithm, in the order that --algorithms, `troupe-run
// keys`, the docs and the reports list them. Row NAME is the AlgorithmDef that
// algorithms/NAME.cpp defines as NAME_algorithm().
#define TROUPE_ALGORITHM_TABLE(ROW) \
    ROW(standard)                   \
    ROW(timer)                      \
    ROW(probabilistic)              \
    ROW(response_threshold)

#define TROUPE_DECLARE(name) const AlgorithmDef& name##_algorithm();
TROUPE_ALGORITHM_TABLE(TROUPE_DECLARE)
#undef TROUPE_DECLARE

std::span<const AlgorithmDef* const> algorithm_table() {
#define TROUPE_ROW(name) &name##_algorithm(),
    static const AlgorithmDef* const table[] = {TROUPE_ALGORITHM_TABLE(TROUPE_ROW)};
#undef TROUPE_ROW
    return table;
}

#undef TROUPE_ALGORITHM_TABLE

std::vector<std::string> base_columns() { return {"obstacle", "puck", "grasping", "beam", "home", "gripper_idle"}; }

void add_uncovered_rows(BehaviourNetwork& n, const std::string& rest) {
    using B = Behaviour;
    n.rows.push_back(row("0X10XX" + rest, B::DropPuck, false,
                         "closed and raised with nothing between the paddles (the puck was taken): open again"));
    n.rows.push_back(row("0X00X0" + rest, B::DropPuck, false,
                         "gripper left part-way and empty (e.g. after a restart): open and lower it again"));
}

std::vector<bool> Algorithm::column_values(const Conditions& c, std::optional<PuckColour>) const {
    return {c.obstacle, c.puck, c.grasping, c.break_beam, c.inside_home, c.gripper_idle};
}

const AlgorithmDef* find_algorithm(std::string_view name) {
    for (const AlgorithmDef* a : algorithm_table())
        if (a->name == name) return a;
    return nullptr;
}

std::vector<std::string> algorithm_names() {
    std::vector<std::string> out;
    for (const AlgorithmDef* a : algorithm_table()) out.emplace_back(a->name);
    return out;
}

std::string algorithm_names_text() {
    const auto names = algorithm_names();
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i)
        out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
    return out;
}

std::unique_ptr<Algorithm> make_algorithm(const std::string& name, const ControllerParams& params) {
    if (const AlgorithmDef* a = find_algorithm(name)) return a->make(params);
    throw std::invalid_argument("unknown algorithm '" + name + "' (expected " + algorithm_names_text() + ")");
}

std::string algorithms_text() {
    const ControllerParams defaults;
    std::string out;
    for (const AlgorithmDef* a : algorithm_table()) {
        out += std::string(a->name) + " (" + std::string(a->title) + "): " + std::string(a->summary) + "\n";
        if (a->keys.empty()) out += "  keys: none\n";
        for (const ParamKey& k : a->keys)
            out += "  " + std::string(k.path) + " = " + number_text_exact(k.get(defaults)) + "  (" + range_text(k) + ")  " +
                   std::string(k.meaning) + "\n";
        std::string values;
        for (std::string_view v : a->values) values += (values.empty() ? "" : ", ") + std::string(v);
        out += "  reports: " + (values.empty() ? std::string("nothing") : values) + "\n";
    }
    return out;
}

}  // namespace troupe::client
