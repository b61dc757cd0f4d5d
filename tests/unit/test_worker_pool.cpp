// The worker pool and the core on it: every index is run once, errors come
// back to the caller, and a trial gives the same readings and state bit for
// bit on 1, 2, 3 or 4 threads (the study's four arenas with each algorithm's
// controllers, the scale worlds, and worlds with objects and mixed models).
#include "../../tools/bench/bench_worlds.hpp"
#include "inprocess_trial.hpp"
#include "scripted_pilot.hpp"
#include "simulation.hpp"
#include "hash.hpp"
#include "worker_pool.hpp"
#include "world_loader.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

using namespace troupe;

namespace {

std::string world_path(const std::string& name) { return std::string(TROUPE_SOURCE_DIR) + "/worlds/" + name; }

// Every reading of every robot, as bits, folded into one number.
std::uint64_t readings_hash(const Simulation& sim) {
    std::uint64_t h = kFnvOffsetBasis;
    auto mix = [&h](const void* p, std::size_t n) { h = fnv1a64_bytes(p, n, h); };
    for (int i = 0; i < sim.robot_count(); ++i) {
        const RobotReadings& r = sim.readings(i);
        mix(r.laser.ranges_m.data(), r.laser.ranges_m.size() * sizeof(float));
        for (const Blob& b : r.blobfinder.blobs) {
            mix(&b.range_m, sizeof b.range_m);
            mix(&b.bearing_rad, sizeof b.bearing_rad);
            mix(&b.left_px, sizeof b.left_px);
            mix(&b.right_px, sizeof b.right_px);
        }
        mix(&r.gripper.break_beam, sizeof r.gripper.break_beam);
        mix(&r.position2d.vx_mps, sizeof r.position2d.vx_mps);
        mix(&r.position2d.stall, sizeof r.position2d.stall);
        for (const RangerData& d : r.devices.rangers) mix(d.ranges_m.data(), d.ranges_m.size() * sizeof d.ranges_m[0]);
        for (const BumperData& d : r.devices.bumpers) mix(d.pressed.data(), d.pressed.size());
        for (const FiducialData& d : r.devices.fiducials)
            for (const FiducialItem& f : d.items) {
                mix(&f.id, sizeof f.id);
                mix(&f.range_m, sizeof f.range_m);
            }
    }
    return h;
}

struct RunResult {
    std::uint64_t state = 0;
    std::uint64_t readings = 0;
    std::int64_t steps = 0;
    bool operator==(const RunResult& o) const { return state == o.state && readings == o.readings && steps == o.steps; }
};

// A whole trial's first `steps` steps with the algorithm's controllers.
RunResult controller_run(const WorldDef& w, const std::string& algorithm, int threads, int steps) {
    InProcessTrial trial(w, algorithm, 7);
    trial.trial().sim().set_threads(threads);
    EXPECT_EQ(trial.sim().threads(), threads);
    std::uint64_t readings = kFnvOffsetBasis;
    for (int k = 0; k < steps && !trial.trial().finished(); ++k) {
        trial.step();
        readings ^= readings_hash(trial.sim()) + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(k);
    }
    return {trial.sim().state_hash(), readings, trial.sim().step_index()};
}

// The scripted wander pilot of the benchmarks on every robot.
RunResult scripted_run(const WorldDef& w, int threads, int steps, StepProfile* profile = nullptr) {
    Simulation sim(w, 3);
    sim.set_threads(threads);
    sim.set_profile(profile);
    std::uint64_t readings = kFnvOffsetBasis;
    for (int k = 0; k < steps; ++k) {
        for (int i = 0; i < sim.robot_count(); ++i) {
            const RobotReadings& r = sim.readings(i);
            test::PilotInput in{r.gps.x_m, r.gps.y_m, r.gps.yaw_rad, r.gripper.break_beam, 1, 1, r.laser.ranges_m};
            const test::PilotOutput out = test::wander(in, 0.05 * (i % 7) - 0.15);
            sim.set_command(i, {out.forward_mps, out.turn_radps, GripperAction::None});
        }
        sim.step();
        readings ^= readings_hash(sim) + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(k);
    }
    return {sim.state_hash(), readings, sim.step_index()};
}

}  // namespace

TEST(WorkerPool, RunsEveryIndexOnceForAnyCountChunkAndThreads) {
    for (const int threads : {1, 2, 3, 5}) {
        WorkerPool pool(threads);
        EXPECT_EQ(pool.threads(), threads);
        for (const int count : {0, 1, 7, 8, 9, 100, 1025})
            for (const int chunk : {1, 3, 8, 64}) {
                std::vector<std::atomic<int>> hits(static_cast<std::size_t>(count));
                pool.parallel_for(count, chunk, [&](int begin, int end) {
                    if (threads > 1) {
                        EXPECT_LE(end - begin, chunk);
                    }
                    for (int i = begin; i < end; ++i) hits[static_cast<std::size_t>(i)].fetch_add(1);
                });
                for (int i = 0; i < count; ++i) ASSERT_EQ(hits[static_cast<std::size_t>(i)].load(), 1) << threads << " " << count << " " << chunk;
            }
    }
}

TEST(WorkerPool, AnExceptionInAChunkReachesTheCallerAndThePoolGoesOn) {
    WorkerPool pool(3);
    EXPECT_THROW(pool.parallel_for(100, 4, [](int begin, int) {
        if (begin == 40) throw std::runtime_error("chunk 10");
    }), std::runtime_error);
    std::atomic<int> sum{0};
    pool.parallel_for(100, 4, [&](int begin, int end) { sum.fetch_add(end - begin); });
    EXPECT_EQ(sum.load(), 100);
}

TEST(WorkerPool, MachineThreadsIsAtLeastOne) { EXPECT_GE(machine_threads(), 1); }

TEST(CoreThreads, TheStudysArenasGiveTheSameTrialOnAnyNumberOfThreads) {
    // Four robots fit one chunk, so these run on one thread whatever is asked;
    // the test holds that asking changes nothing.
    for (const char* world : {"env1.yaml", "env2.yaml", "env3.yaml", "env4.yaml"}) {
        const WorldDef w = load_world_file(world_path(world));
        for (const char* algorithm : {"standard", "timer", "probabilistic"}) {
            const RunResult one = controller_run(w, algorithm, 1, 1500);
            for (const int threads : {2, 4}) EXPECT_EQ(controller_run(w, algorithm, threads, 1500), one) << world << " " << algorithm << " " << threads;
        }
    }
}

TEST(CoreThreads, ScaleWorldsGiveTheSameTrialOnOneTwoThreeAndFourThreads) {
    for (const int robots : {16, 64, 256}) {
        const WorldDef w = bench::scale_world(robots);
        const int steps = robots <= 64 ? 300 : 80;
        const RunResult one = scripted_run(w, 1, steps);
        for (const int threads : {2, 3, 4}) EXPECT_EQ(scripted_run(w, threads, steps), one) << robots << " robots, " << threads << " threads";
        // With the study's controllers too: grasps, releases and deposits on many threads.
        const RunResult standard = controller_run(w, "standard", 1, steps);
        EXPECT_EQ(controller_run(w, "standard", 3, steps), standard) << robots << " robots";
    }
}

TEST(CoreThreads, WorldsWithObjectsPlansAndMixedModelsGiveTheSameTrialOnAnyNumberOfThreads) {
    for (const char* world : {"obstacles.yaml", "mixed_team.yaml", "building.yaml"}) {
        const WorldDef w = load_world_file(world_path(world));
        const int steps = std::string(world) == "building.yaml" ? 150 : 600;
        const RunResult one = controller_run(w, "standard", 1, steps);
        EXPECT_EQ(controller_run(w, "standard", 2, steps), one) << world;
        EXPECT_EQ(controller_run(w, "standard", 4, steps), one) << world;
    }
}

TEST(CoreThreads, AProfileSplitsTheStepIntoPhasesAndChangesNothing) {
    const WorldDef w = bench::scale_world(16);
    const RunResult plain = scripted_run(w, 1, 200);
    StepProfile profile;
    EXPECT_EQ(scripted_run(w, 1, 200, &profile), plain);
    EXPECT_EQ(profile.steps, 200);
    EXPECT_GT(profile.physics_s, 0.0);
    EXPECT_GT(profile.laser_s, 0.0);
    EXPECT_GT(profile.blobfinder_s, 0.0);
    EXPECT_LE(profile.laser_s + profile.blobfinder_s + profile.gripper_s + profile.other_devices_s, profile.sensing_s * 1.0001);
}
