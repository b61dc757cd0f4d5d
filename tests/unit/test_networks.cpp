// Every row of every behaviour network, and every combination the study's
// tables leave uncovered, gives the documented behaviour.
#include "algorithms.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace troupe::client;
using B = Behaviour;

namespace {

// Values for a network's columns by name; unnamed columns are false.
std::vector<bool> values(const BehaviourNetwork& n, std::initializer_list<std::pair<const char*, bool>> set) {
    std::vector<bool> v(n.columns.size(), false);
    for (const auto& [name, value] : set) {
        const int c = n.column(name);
        EXPECT_GE(c, 0) << name;
        if (c >= 0) v[static_cast<std::size_t>(c)] = value;
    }
    return v;
}

B chosen(const BehaviourNetwork& n, const std::vector<bool>& v) {
    const int r = select_row(n, v);
    EXPECT_GE(r, 0);
    return r >= 0 ? n.rows[static_cast<std::size_t>(r)].behaviour : B::RandomWalk;
}

// Every assignment of the network's columns (the tables have at most 8).
template <class F>
void for_every_input(const BehaviourNetwork& n, F&& f) {
    const std::size_t k = n.columns.size();
    for (unsigned bits = 0; bits < (1u << k); ++bits) {
        std::vector<bool> v(k);
        for (std::size_t i = 0; i < k; ++i) v[i] = (bits >> i) & 1u;
        f(v);
    }
}

const BehaviourNetwork& network_of(const char* algorithm) { return find_algorithm(algorithm)->network(); }

// Every algorithm's network, from the table.
std::vector<const BehaviourNetwork*> networks() {
    std::vector<const BehaviourNetwork*> out;
    for (const AlgorithmDef* a : algorithm_table()) out.push_back(&a->network());
    return out;
}
const std::vector<const BehaviourNetwork*> all_networks = networks();

}  // namespace

TEST(Networks, EveryInputChoosesExactlyOneBehaviour) {
    for (const BehaviourNetwork* n : all_networks) {
        SCOPED_TRACE(n->name);
        for_every_input(*n, [&](const std::vector<bool>& v) { EXPECT_GE(select_row(*n, v), 0); });
    }
}

TEST(Networks, TheStudysRowsExcludeOneAnother) {
    for (const BehaviourNetwork* n : all_networks) {
        SCOPED_TRACE(n->name);
        for_every_input(*n, [&](const std::vector<bool>& v) {
            int matches = 0;
            for (const NetworkRow& row : n->rows) {
                if (!row.from_study) continue;
                BehaviourNetwork one{n->name, n->columns, {row}};
                matches += select_row(one, v) == 0;
            }
            EXPECT_LE(matches, 1);
        });
    }
}

TEST(Networks, EveryRowIsReachable) {
    for (const BehaviourNetwork* n : all_networks) {
        SCOPED_TRACE(n->name);
        std::set<int> reached;
        for_every_input(*n, [&](const std::vector<bool>& v) { reached.insert(select_row(*n, v)); });
        EXPECT_EQ(reached.size(), n->rows.size());
    }
}

// Table 2 (Standard), row by row; the gripper is open and lowered unless said otherwise.
TEST(StandardNetwork, Rows) {
    const auto& n = network_of("standard");
    EXPECT_EQ(chosen(n, values(n, {{"puck", true}, {"gripper_idle", true}})), B::VisualServo);
    EXPECT_EQ(chosen(n, values(n, {{"beam", true}, {"gripper_idle", true}})), B::GraspPuck);
    EXPECT_EQ(chosen(n, values(n, {{"beam", true}, {"puck", true}})), B::GraspPuck);
    EXPECT_EQ(chosen(n, values(n, {{"grasping", true}, {"beam", true}})), B::Homing);
    EXPECT_EQ(chosen(n, values(n, {{"grasping", true}, {"beam", true}, {"home", true}})), B::DropPuck);
    EXPECT_EQ(chosen(n, values(n, {{"obstacle", true}})), B::CollisionAvoidance);
    EXPECT_EQ(chosen(n, values(n, {{"obstacle", true}, {"grasping", true}, {"beam", true}})), B::CollisionAvoidance);
    EXPECT_EQ(chosen(n, values(n, {{"gripper_idle", true}})), B::RandomWalk);
    EXPECT_EQ(chosen(n, values(n, {{"gripper_idle", true}, {"home", true}})), B::RandomWalk);
}

TEST(StandardNetwork, UncoveredCombinations) {
    const auto& n = network_of("standard");
    // Paddles closed and raised with nothing between them: the puck was taken; open again.
    EXPECT_EQ(chosen(n, values(n, {{"grasping", true}})), B::DropPuck);
    EXPECT_EQ(chosen(n, values(n, {{"grasping", true}, {"puck", true}, {"home", true}})), B::DropPuck);
    // Empty gripper left part-way (closed or raised): open and lower it before anything else.
    EXPECT_EQ(chosen(n, values(n, {{"puck", true}})), B::DropPuck);
    EXPECT_EQ(chosen(n, values(n, {})), B::DropPuck);
    // ...but an obstacle still comes first.
    EXPECT_EQ(chosen(n, values(n, {{"obstacle", true}, {"grasping", true}})), B::CollisionAvoidance);
}

TEST(TimerNetwork, Rows) {
    const auto& n = network_of("timer");
    EXPECT_EQ(chosen(n, values(n, {{"puck", true}, {"gripper_idle", true}, {"timer_ready", true}})), B::VisualServo);
    EXPECT_EQ(chosen(n, values(n, {{"puck", true}, {"gripper_idle", true}, {"timer_ready", false}})), B::RandomWalk);
    EXPECT_EQ(chosen(n, values(n, {{"beam", true}, {"gripper_idle", true}})), B::GraspPuck);
    EXPECT_EQ(chosen(n, values(n, {{"beam", true}, {"puck", true}, {"gripper_idle", true}, {"timer_ready", true}})), B::GraspPuck);
    EXPECT_EQ(chosen(n, values(n, {{"grasping", true}, {"beam", true}})), B::Homing);
    EXPECT_EQ(chosen(n, values(n, {{"grasping", true}, {"beam", true}, {"home", true}})), B::DropPuck);
    EXPECT_EQ(chosen(n, values(n, {{"obstacle", true}, {"timer_ready", true}})), B::CollisionAvoidance);
    EXPECT_EQ(chosen(n, values(n, {{"gripper_idle", true}})), B::RandomWalk);
}

TEST(TimerNetwork, AnIgnoredPuckBetweenThePaddlesIsTurnedAwayFromNotGrasped) {
    const auto& n = network_of("timer");
    EXPECT_EQ(chosen(n, values(n, {{"puck", true}, {"beam", true}, {"gripper_idle", true}})), B::CollisionAvoidance);
}

TEST(ProbabilisticNetwork, Rows) {
    const auto& n = network_of("probabilistic");
    EXPECT_EQ(chosen(n, values(n, {{"puck", true}, {"gripper_idle", true}, {"ignore", false}})), B::VisualServo);
    EXPECT_EQ(chosen(n, values(n, {{"puck", true}, {"gripper_idle", true}, {"ignore", true}})), B::RandomWalk);
    EXPECT_EQ(chosen(n, values(n, {{"beam", true}, {"gripper_idle", true}, {"ignore", true}})), B::GraspPuck);
    EXPECT_EQ(chosen(n, values(n, {{"grasping", true}, {"beam", true}, {"drop", false}})), B::Homing);
    EXPECT_EQ(chosen(n, values(n, {{"grasping", true}, {"beam", true}, {"drop", true}})), B::DropPuck);
    EXPECT_EQ(chosen(n, values(n, {{"grasping", true}, {"beam", true}, {"home", true}})), B::DropPuck);
    EXPECT_EQ(chosen(n, values(n, {{"obstacle", true}, {"drop", true}})), B::CollisionAvoidance);
    EXPECT_EQ(chosen(n, values(n, {{"gripper_idle", true}, {"drop", true}})), B::RandomWalk);
}

TEST(Networks, RowPatternsRejectOtherCharacters) {
    EXPECT_THROW(row("01Z", B::RandomWalk, true), std::invalid_argument);
}
