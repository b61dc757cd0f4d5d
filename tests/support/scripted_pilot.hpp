// A scripted test pilot: not a study algorithm, just enough driving to
// exercise the server. "fetch" drives to a known point by GPS, grasps what is
// there, carries it into home (x < home_x_m) and drops it; "wander" drives in
// a fixed arc and turns away from walls, for throughput benchmarks.
// Pure logic over a robot's own readings, shared by the in-process tests and
// benchmarks and by troupe-scripted-robot.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

namespace troupe::test {

struct PilotInput {
    double x_m = 0, y_m = 0, heading_rad = 0;  // GPS
    bool beam = false;
    int paddles = 1, lift = 1;                  // 1 open/down, 2 closed/up, 3 moving
    std::span<const float> ranges_m;            // laser, first beam at the robot's right
};

struct PilotOutput {
    double forward_mps = 0, turn_radps = 0;
    std::int8_t gripper = 0;  // troupe_lcm::gripper_cmd_t action
};

class FetchPilot {
public:
    enum class Phase { Go, Grasp, Carry, Drop, BackOff, Done };

    FetchPilot(double target_x_m, double target_y_m, double home_x_m)
        : tx_(target_x_m), ty_(target_y_m), home_x_(home_x_m) {}

    Phase phase() const { return phase_; }

    PilotOutput decide(const PilotInput& in) {
        PilotOutput out;
        switch (phase_) {
            case Phase::Go:
                if (in.beam) { phase_ = Phase::Grasp; return decide(in); }
                steer(in, tx_, ty_, 0.25, out);
                break;
            case Phase::Grasp:
                if (in.paddles != 2) out.gripper = 2;       // CLOSE
                else if (in.lift != 2) out.gripper = 3;     // LIFT
                else { phase_ = Phase::Carry; return decide(in); }
                break;
            case Phase::Carry:
                if (in.x_m < home_x_ - 0.3) { phase_ = Phase::Drop; return decide(in); }
                steer(in, home_x_ - 0.5, in.y_m, 0.3, out);
                break;
            case Phase::Drop:
                if (in.lift != 1) out.gripper = 4;          // LOWER
                else if (in.paddles != 1) out.gripper = 1;  // OPEN
                else { phase_ = Phase::BackOff; return decide(in); }
                break;
            case Phase::BackOff:
                out.forward_mps = -0.2;
                if (++backoff_steps_ >= 10) phase_ = Phase::Done;
                break;
            case Phase::Done: break;
        }
        return out;
    }

private:
    static void steer(const PilotInput& in, double x, double y, double speed, PilotOutput& out) {
        double err = std::atan2(y - in.y_m, x - in.x_m) - in.heading_rad;
        err = std::atan2(std::sin(err), std::cos(err));
        out.turn_radps = std::clamp(2.0 * err, -1.5, 1.5);
        out.forward_mps = std::abs(err) < 0.4 ? speed : 0.0;
    }

    double tx_, ty_, home_x_;
    Phase phase_ = Phase::Go;
    int backoff_steps_ = 0;
};

// Drives forward on a gentle arc; turns on the spot while anything is near.
inline PilotOutput wander(const PilotInput& in, double arc_turn_radps) {
    PilotOutput out;
    float nearest = 1e9f;
    for (float r : in.ranges_m) nearest = std::min(nearest, r);
    if (nearest < 0.6f) out.turn_radps = 0.7;
    else {
        out.forward_mps = 0.3;
        out.turn_radps = arc_turn_radps;
    }
    return out;
}

}  // namespace troupe::test
