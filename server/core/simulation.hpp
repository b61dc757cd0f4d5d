// The arena: robots, pucks and walls in a Box2D world, advanced one step at a
// time, with every robot's device readings computed at each step boundary.
//
// This is the simulation core. It knows nothing of LCM, YAML, files or the
// command line; the server, the tests and the benchmarks all drive it through
// this class. One step, in this order and nowhere else:
//   1. actuate  - each robot (index order) takes its command: motor velocities
//                 (clamped) and its gripper action; paddles that finish closing
//                 grip the puck in the break-beam zone, paddles that begin to
//                 open release theirs (inside home: removed and deposited);
//   2. physics  - Box2D advances time_step_s (in physics_substeps parts);
//                 carried pucks are placed in their grippers;
//   3. metric   - the step's deposits update the sequential utility;
//   4. clock    - the step index advances; the trial may end;
//   5. sense    - every robot's readings are computed for the new step.
// Readings for step 0 exist right after construction.
#pragma once

#include "metric.hpp"
#include "readings.hpp"
#include "world_def.hpp"

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

namespace troupe {

enum class PuckStatus : std::uint8_t { InArena = 0, Carried = 1, Home = 2, Removed = 3 };
enum class EndReason : std::uint8_t { Running = 0, AllPucksHome, TimeLimit };

std::string_view name_of(PuckStatus status);  // "arena", "carried", "home", "removed"

// What one step() did to the pucks, in robot index order: the puck each
// gripper closed on, and each puck released (inside home: deposited).
struct GraspEvent {
    int robot = 0;  // index into WorldDef::robots
    int puck = 0;   // index into WorldDef::pucks
};
struct ReleaseEvent {
    int robot = 0;
    int puck = 0;
    bool home = false;  // released inside the home region: removed and deposited
};
struct SimStepEvents {
    std::vector<GraspEvent> grasps;
    std::vector<ReleaseEvent> releases;
};

// Where the steps' time went, summed over the steps taken while a profile was
// attached (Simulation::set_profile). Sensing is split by device only with one
// thread; with more, the split fields stay 0 and sensing_s is the wall time.
struct StepProfile {
    std::int64_t steps = 0;
    double actuate_s = 0.0;      // commands, gripper actions, grasps and releases
    double physics_s = 0.0;      // Box2D's step and carried pucks placed
    double bookkeeping_s = 0.0;  // metric, clock, and the scene's refresh (positions, grids)
    double sensing_s = 0.0;      // every robot's readings
    double laser_s = 0.0;
    double blobfinder_s = 0.0;
    double gripper_s = 0.0;        // break-beam and gripper state, GPS, position2d
    double other_devices_s = 0.0;  // rangers, bumpers, fiducial finders
};

struct Deposit {
    std::int64_t step = 0;  // the step during which the puck was released in home
    Colour colour = Colour::Red;
    int robot = 0;          // index into WorldDef::robots
    int puck = 0;           // index into WorldDef::pucks
    double util_gain = 0.0; // what the deposit added to Util
};

class Simulation {
public:
    Simulation(const WorldDef& world, std::uint64_t seed);
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    const WorldDef& world() const;
    int robot_count() const;
    int puck_count() const;
    int robot_index(std::string_view name) const;  // -1 when there is no such robot

    // The command holds until the next call (the gripper action acts once).
    // NaN becomes 0 and values beyond the limits are clamped; returns true if so.
    bool set_command(int robot, const RobotCommand& command);

    void step();

    // Sensing on `threads` threads in all (>= 1; the default is 1). Any count gives
    // the same readings and state bit for bit: each robot's sensing writes only its own.
    void set_threads(int threads);
    int threads() const;
    // Times each phase of every step into *profile until set_profile(nullptr); the caller owns it.
    void set_profile(StepProfile* profile);

    std::int64_t step_index() const;
    double sim_time_s() const;
    bool finished() const { return end_reason() != EndReason::Running; }
    EndReason end_reason() const;
    const SequentialUtility& metric() const;
    const std::vector<Deposit>& deposits() const;  // in step order, then robot order
    // What the last step() did (empty before the first).
    const SimStepEvents& last_step_events() const;

    const RobotReadings& readings(int robot) const;
    // The robot's model (its body and devices), one of world().models().
    const RobotModel& robot_model(int robot) const;
    Pose2 robot_pose(int robot) const;
    Pose2 puck_pose(int puck) const;
    PuckStatus puck_status(int puck) const;
    Colour puck_colour(int puck) const;
    int held_puck(int robot) const;    // the puck in the robot's gripper; -1 when none
    int puck_holder(int puck) const;   // the robot holding the puck; -1 when none
    // Movable objects (world().objects, in that order): where each is and its kind (into world().object_kinds).
    int object_count() const;
    Pose2 object_pose(int object) const;
    int object_kind(int object) const;

    // Fault injection: moves a body, dropping a carried puck from its gripper.
    // Returns false for a pose outside the arena or a puck already home.
    bool set_robot_pose(int robot, const Pose2& pose);
    bool set_puck_pose(int puck, const Pose2& pose);

    // A world that changes during the trial (world events). Made between steps,
    // their grasps and releases count with the next step's events. world()
    // grows with what is added.
    // A robot or puck added at a pose inside the arena; its index, or -1 for a pose outside it.
    int add_robot(const RobotDef& robot);
    int add_puck(const PuckDef& puck);
    // Takes a puck out of the task (from the floor or a gripper): its colour's total drops. False when home or gone.
    bool remove_puck(int puck);
    // A disabled robot has failed: its motors are off, its gripper does not move, commands are ignored.
    void set_robot_enabled(int robot, bool enabled);
    bool robot_enabled(int robot) const;
    // Opens the robot's gripper on its puck where it stands (inside home that is a deposit). False when it holds none.
    bool drop_held_puck(int robot);
    // Whether a disc of radius_m at p lies inside the arena, clear of its walls, of every robot and of every puck on the floor.
    bool is_free(const Vec2& p, double radius_m) const;

    // FNV-1a over every robot's and puck's pose bits and every puck's status.
    std::uint64_t state_hash() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace troupe
