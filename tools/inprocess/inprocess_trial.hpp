// A whole trial in one process: a Trial and one Controller per robot,
// connected through the very wire types the server and the robot processes
// use (core readings -> robot_data_t -> the robot's readings; the robot's
// command -> robot_cmd_t -> core command), minus the sockets. It ends in
// exactly the state of the same trial run as troupe-server and troupe-robot
// processes over LCM (RobotScenario.OverLcmAndInProcess...), so the runner
// (--engine inprocess), the benchmarks and the tests can use it in their place.
#pragma once

#include "controller.hpp"
#include "trial.hpp"
#include "trial_recorder.hpp"

#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/robot_data_t.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace troupe {

class InProcessTrial {
public:
    // Throws std::invalid_argument for an unknown algorithm. With algorithm "" no robot
    // has a controller: the caller drives every one (drive()).
    InProcessTrial(const WorldDef& world, const std::string& algorithm, std::uint64_t seed,
                   const client::ControllerParams& params = {}, TrialOptions options = {});

    // Sees every robot's decision, each step, before its command is applied.
    using DecisionObserver = std::function<void(int robot, const client::Decision&, const Trial&)>;

    // Hooks must be added before the first step.
    void add_hook(TrialHook& hook) { trial_.add_hook(hook); }
    // Records the trial (an LCM event log, as one over LCM would be); before the first step.
    void record(TrialRecorder& recorder);
    // One step: every robot decides on its readings, then the trial steps.
    void step(const DecisionObserver& observe = {});
    // Steps until the trial ends, or until max_steps steps have been taken in all (max_steps >= 0).
    void run(std::int64_t max_steps = -1, const DecisionObserver& observe = {});

    // Robots driven by the caller (a Python controller, a learner): step() leaves
    // their commands to set_wire_command(), which holds until the next call, as a
    // robot process's would. A driven robot has no controller, also after a
    // world event's restart; a robot that joins is driven when the algorithm is "".
    void drive(int robot);
    bool driven(int robot) const;
    // The robot's readings at the current step exactly as a robot process gets
    // them (the wire's types and rounding), encoded at most once a step.
    const troupe_lcm::robot_data_t& wire_readings(int robot);
    // Whether the robot's process runs (a world event's kill stops it until its recover), and how many
    // times it has been started afresh (0 at the start; a recover or a join counts one more): a driven
    // robot's controller starts afresh then, as a new process would.
    bool running(int robot) const;
    int restarts(int robot) const;
    // A command as a robot process sends it (the wire's types), for a driven robot;
    // true when it was clamped. Throws std::invalid_argument for a robot not driven.
    bool set_wire_command(int robot, const troupe_lcm::robot_cmd_t& command);

    Trial& trial() { return trial_; }
    const Trial& trial() const { return trial_; }
    const Simulation& sim() const { return trial_.sim(); }
    client::Controller& controller(int robot) { return *controllers_.at(static_cast<std::size_t>(robot)); }

private:
    std::unique_ptr<client::Controller> make_controller(const std::string& robot) const;
    void act_on_events();

    Trial trial_;
    std::string algorithm_;
    client::ControllerParams params_;
    std::uint64_t seed_;
    std::vector<std::unique_ptr<client::Controller>> controllers_;  // null while a robot's process is dead
    std::int64_t acted_step_ = -1;
    std::vector<std::uint8_t> driven_;                     // per robot: 1 when the caller drives it
    std::vector<std::uint8_t> killed_;                     // per robot: 1 while a kill has stopped its process
    std::vector<int> restarts_;                            // per robot: restarts() 
    std::vector<troupe_lcm::robot_data_t> wire_;           // wire_readings(), per robot
    std::vector<std::int64_t> wire_step_;                  // the step each of wire_ was encoded at; -1 none
    troupe_lcm::robot_data_t data_{};
    troupe_lcm::robot_cmd_t cmd_{};
    TrialRecorder* recorder_ = nullptr;
};

}  // namespace troupe
