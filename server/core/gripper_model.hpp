// The two-degree-of-freedom gripper as a timed state machine.
//
// Paddles and lift each move between two end states; a motion takes a fixed
// number of steps (SPEC Reading: not zero). A motion started in the opposite
// direction mid-way reverses from where it is. STOP freezes both motions where
// they are (they read as moving). Which puck is held is the Simulation's
// business; this model only says when the paddles have just closed or begun to open.
#pragma once

#include "readings.hpp"

namespace troupe {

struct GripperEvents {
    bool closed_now = false;   // the paddles finished closing during this step
    bool opening_now = false;  // the paddles began opening during this step
};

class GripperModel {
public:
    GripperModel(int paddle_steps, int lift_steps);

    // Applies a command at the start of a step, then advances one step.
    GripperEvents step(GripperAction action);

    PaddleState paddles() const;
    LiftState lift() const;
    bool closed_and_raised() const { return paddle_pos_ == paddle_steps_ && lift_pos_ == lift_steps_; }

private:
    // Positions count steps from open / down (0) to closed / up (full).
    int paddle_steps_, lift_steps_;
    int paddle_pos_ = 0, lift_pos_ = 0;
    int paddle_dir_ = 0, lift_dir_ = 0;  // -1, 0, +1
};

}  // namespace troupe
