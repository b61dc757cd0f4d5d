// The three foraging algorithms of SPEC section 5: each a behaviour network
// (the study's table, plus troupe's rows for the combinations the table leaves
// undefined) and the per-step state that fills the network's columns.
//
// Every network's first columns are the five activation conditions, then
// gripper_idle, then the algorithm's own (timer_ready; ignore, drop).
#pragma once

#include "conditions.hpp"
#include "network.hpp"
#include "params.hpp"
#include "rng.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace troupe::client {

class Algorithm {
public:
    virtual ~Algorithm() = default;
    virtual std::string name() const = 0;
    virtual const BehaviourNetwork& network() const = 0;
    // Called once at the start of every step, before any column is read.
    virtual void begin_step(Stream&) {}
    // Values for every column of network(), given this step's conditions.
    virtual std::vector<bool> column_values(const Conditions& c, std::optional<PuckColour> carried) const;
    // Called when the network chose row (not when a running behaviour kept control).
    virtual void on_selected(int, const Conditions&) {}
    // Called once at the end of every step.
    virtual void end_step() {}

    virtual long timer() const { return -1; }
    virtual double ignore_draw() const { return -1.0; }
    virtual double drop_draw() const { return -1.0; }
};

// The five conditions and gripper_idle, in column order.
std::vector<std::string> base_columns();

const BehaviourNetwork& standard_network();
const BehaviourNetwork& timer_network();
const BehaviourNetwork& probabilistic_network();

std::unique_ptr<Algorithm> make_algorithm(const std::string& name, const ControllerParams& params);
std::vector<std::string> algorithm_names();

}  // namespace troupe::client
