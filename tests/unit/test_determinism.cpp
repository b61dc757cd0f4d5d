// Same world, same seed, same build: the same trajectory, bit for bit.
// The golden value pins a fixed scripted run of env1; a change that moves any
// body by one bit changes it (update it deliberately, saying why).
#include "scripted_pilot.hpp"
#include "simulation.hpp"
#include "world_loader.hpp"

#include <gtest/gtest.h>

using namespace troupe;

namespace {
std::uint64_t scripted_run_hash(int steps) {
    const WorldDef w = load_world_file(std::string(TROUPE_SOURCE_DIR) + "/worlds/env1.yaml");
    Simulation sim(w, 2024);
    for (int k = 0; k < steps; ++k) {
        for (int i = 0; i < sim.robot_count(); ++i) {
            const RobotReadings& r = sim.readings(i);
            test::PilotInput in{r.gps.x_m, r.gps.y_m, r.gps.yaw_rad, r.gripper.break_beam, 1, 1, r.laser.ranges_m};
            const test::PilotOutput out = test::wander(in, 0.1 * (i + 1));
            sim.set_command(i, {out.forward_mps, out.turn_radps, GripperAction::None});
        }
        sim.step();
    }
    return sim.state_hash();
}
}  // namespace

TEST(Determinism, TheSameRunTwiceInOneProcessGivesTheSameHash) {
    EXPECT_EQ(scripted_run_hash(600), scripted_run_hash(600));
}

TEST(Determinism, GoldenHashOfAFixedScriptedRun) {
    EXPECT_EQ(scripted_run_hash(600), 0x8e4d19aba6c3dc3eULL) << std::hex << scripted_run_hash(600);
}
