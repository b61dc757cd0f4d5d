#include "controller.hpp"

#include <algorithm>
#include <cmath>

namespace troupe::client {

Controller::Controller(const std::string& robot_name, std::unique_ptr<Algorithm> algorithm, ControllerParams params,
                       HomeRegion home, std::uint64_t seed)
    : params_(std::move(params)), home_(home), random_(seed, "robot/" + robot_name),
      algorithm_(std::move(algorithm)), behaviours_(params_, home_, random_) {}

void Controller::set_extra_homes(std::vector<HomeRegion> homes) {
    if (homes.empty()) return;
    homes_.clear();
    homes_.push_back(home_);
    for (const HomeRegion& h : homes) homes_.push_back(h);
}

namespace {

double distance_to(const HomeRegion& h, double x, double y) {
    return std::hypot(x - std::clamp(x, h.x_min_m, h.x_max_m), y - std::clamp(y, h.y_min_m, h.y_max_m));
}

}  // namespace

const Decision& Controller::step(const Readings& readings) {
    if (!homes_.empty()) {
        std::size_t nearest = 0;
        for (std::size_t k = 1; k < homes_.size(); ++k)
            if (distance_to(homes_[k], readings.gps.x_m, readings.gps.y_m) <
                distance_to(homes_[nearest], readings.gps.x_m, readings.gps.y_m))
                nearest = k;
        home_ = homes_[nearest];
    }
    Decision d;
    d.conditions = sense_conditions(readings, params_, home_);
    const Conditions& c = d.conditions;
    algorithm_->begin_step(random_, c);

    // Which puck is held is not sensed (the carried puck is not in view): the
    // controller remembers the colour it saw when the grasp began.
    if (c.gripper_idle && !c.break_beam) carried_.reset();

    if (started_ && behaviours_.busy()) {
        d.behaviour = last_.behaviour;
    } else {
        const BehaviourNetwork& net = algorithm_->network();
        d.network_row = select_row(net, algorithm_->column_values(c, carried_));
        d.behaviour = d.network_row >= 0 ? net.rows[static_cast<std::size_t>(d.network_row)].behaviour : Behaviour::RandomWalk;
        if (d.network_row >= 0) algorithm_->on_selected(d.network_row, c);
        const bool rerun = d.behaviour == Behaviour::CollisionAvoidance || d.behaviour == Behaviour::GraspPuck ||
                           d.behaviour == Behaviour::DropPuck;
        if (!started_ || d.behaviour != last_.behaviour || rerun) behaviours_.start(d.behaviour, c);
        if (d.behaviour == Behaviour::GraspPuck && !carried_) carried_ = c.det;
    }
    started_ = true;
    d.command = behaviours_.run(d.behaviour, readings, c);
    d.carried = carried_;
    algorithm_->end_step(carried_);
    last_ = d;
    return last_;
}

}  // namespace troupe::client
