// What a hook of a Trial sees, and the hook interface itself (in the manner of
// ARGoS loop functions): the experiment's own logic (statistics, stall
// detection, scripted world events, recording, fault injection) lives in
// hooks, never in Trial::step(). The order in which hooks are called is in
// trial.hpp.
#pragma once

#include "simulation.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace troupe {

class Trial;
struct AppliedEvent;
struct WorldEvent;
enum class TrialEnd : std::uint8_t;

// A robot that stopped answering during the step (detached by the server, or
// failed), in the order they were noted.
struct DetachEvent {
    int robot = 0;
    std::string reason;
};

// Everything that happened during one step, as arrays in a stable order
// (robot index order within each), so a hook need not poll the world.
struct StepEvents {
    std::int64_t step = 0;                // the step taken: from step to step + 1
    std::span<const GraspEvent> grasps;   // paddles that closed on a puck
    std::span<const ReleaseEvent> releases;  // pucks let go (home = deposited)
    std::span<const Deposit> deposits;    // this step's deposits, with their Util gains
    std::vector<DetachEvent> detaches;
    std::span<const AppliedEvent> world_events;  // world events applied at the start of this step
};

// Every input a driver gives the trial, as it is given, in order: what a
// recording must keep for the trial to be re-simulated from its world and seed
// (server/io/resim_recording.hpp), and what a re-simulation checks
// against. Commands are as given, before clamping.
class TrialInputObserver {
public:
    virtual ~TrialInputObserver() = default;
    virtual void command(int robot, const RobotCommand& command, std::string_view behaviour) = 0;
    virtual void detach(int robot, std::string_view reason) = 0;
    virtual void scheduled(const WorldEvent& event) = 0;
    // A robot or puck moved from outside (the supervisor's SET_POSE): object as the
    // supervisor names it, a robot's name or "puck:<index>".
    virtual void moved(std::string_view object, const Pose2& pose) = 0;
    virtual void ended(TrialEnd reason) = 0;
};

class TrialHook {
public:
    virtual ~TrialHook() = default;
    // Before the readings of the trial's current step are handed out: the
    // place to change the world (scripted events, faults).
    virtual void pre_step(Trial&) {}
    // After a step, with what happened during it.
    virtual void post_step(Trial&, const StepEvents&) {}
    // Once, when the trial has ended for whatever reason.
    virtual void finished(Trial&) {}
};

}  // namespace troupe
