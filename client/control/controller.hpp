// One robot's controller: conditions from its readings, arbitration by its
// algorithm's behaviour network, and the active behaviour's command. The same
// code runs in a troupe-robot process and in-process in tests.
#pragma once

#include "algorithms.hpp"
#include "behaviours.hpp"
#include "conditions.hpp"
#include "params.hpp"
#include "device_proxies.hpp"
#include "rng.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace troupe::client {

struct Decision {
    Behaviour behaviour = Behaviour::RandomWalk;
    int network_row = -1;  // -1: a run-to-completion behaviour kept control
    Conditions conditions;
    std::optional<PuckColour> carried;
    Command command;
};

class Controller {
public:
    // seed: the trial's seed; the robot's stream derives from it and robot_name.
    Controller(const std::string& robot_name, std::unique_ptr<Algorithm> algorithm, ControllerParams params,
               HomeRegion home, std::uint64_t seed);
    // The behaviours hold references into the controller: it stays where it was made.
    Controller(const Controller&) = delete;
    Controller& operator=(const Controller&) = delete;

    // More home regions besides the one given at construction: from then on the
    // controller heads for, and counts as home, the one nearest its GPS position
    // at each step (the first on a tie). None: the one home, as in the study.
    void set_extra_homes(std::vector<HomeRegion> homes);

    const Decision& step(const Readings& readings);
    const Decision& last() const { return last_; }
    const Algorithm& algorithm() const { return *algorithm_; }
    const Behaviours& behaviours() const { return behaviours_; }

private:
    ControllerParams params_;
    HomeRegion home_;                // the home it heads for now (Behaviours holds a reference to it)
    std::vector<HomeRegion> homes_;  // every home, the first one first, when there are extra ones
    Stream random_;
    std::unique_ptr<Algorithm> algorithm_;
    Behaviours behaviours_;
    bool started_ = false;
    std::optional<PuckColour> carried_;  // colour of the puck believed held
    Decision last_;
};

}  // namespace troupe::client
