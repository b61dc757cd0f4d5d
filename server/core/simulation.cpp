#include "simulation_impl.hpp"

#include "box2d_timers.hpp"
#include "hash.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace troupe {

std::string_view name_of(PuckStatus status) {
    switch (status) {
        case PuckStatus::InArena: return "arena";
        case PuckStatus::Carried: return "carried";
        case PuckStatus::Home: return "home";
        case PuckStatus::Removed: return "removed";
    }
    return "arena";
}

namespace {

double finite_or_zero(double v, bool& changed) {
    if (std::isfinite(v)) return v;
    changed = true;
    return 0.0;
}

double clamp_abs(double v, double limit, bool& changed) {
    const double c = std::clamp(v, -limit, limit);
    if (c != v) changed = true;
    return c;
}

}  // namespace

Simulation::Simulation(const WorldDef& world, std::uint64_t seed) : impl_(std::make_unique<Impl>(world, seed)) { quiet_box2d_timers(); }
Simulation::~Simulation() = default;

const WorldDef& Simulation::world() const { return impl_->world; }
int Simulation::robot_count() const { return static_cast<int>(impl_->robots.size()); }
int Simulation::puck_count() const { return static_cast<int>(impl_->pucks.size()); }

int Simulation::robot_index(std::string_view name) const {
    for (std::size_t i = 0; i < impl_->world.robots.size(); ++i)
        if (impl_->world.robots[i].name == name) return static_cast<int>(i);
    return -1;
}

bool Simulation::set_command(int robot, const RobotCommand& command) {
    const RobotBodyDef& m = impl_->robots[static_cast<std::size_t>(robot)].model->body;
    bool changed = false;
    RobotCommand c = command;
    c.forward_mps = clamp_abs(finite_or_zero(c.forward_mps, changed), m.max_speed_mps, changed);
    c.turn_radps = clamp_abs(finite_or_zero(c.turn_radps, changed), deg_to_rad(m.max_turn_rate_dps), changed);
    if (static_cast<int>(c.gripper) > static_cast<int>(GripperAction::Stop)) {
        c.gripper = GripperAction::None;
        changed = true;
    }
    impl_->robots[static_cast<std::size_t>(robot)].command = c;
    return changed;
}

void Simulation::step() {
    if (finished()) return;
    impl_->step_events = std::move(impl_->pending_events);
    impl_->pending_events = {};
    impl_->stepping = true;
    // Runs phase, adding its time to profile->*field when a profile is attached.
    StepProfile* const profile = impl_->profile;
    auto timed = [profile](double StepProfile::*field, auto&& phase) {
        if (profile == nullptr) return phase();
        const auto t0 = std::chrono::steady_clock::now();
        phase();
        profile->*field += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    timed(&StepProfile::actuate_s, [this] { impl_->actuate(); });
    timed(&StepProfile::physics_s, [this] { impl_->advance_physics(); });
    timed(&StepProfile::bookkeeping_s, [this] {
        impl_->update_metric_and_clock();
        impl_->stepping = false;
        impl_->refresh_scene();
    });
    impl_->profile_devices = {};
    timed(&StepProfile::sensing_s, [this] { impl_->sense_robots(); });
    if (profile == nullptr) return;
    profile->laser_s += impl_->profile_devices.laser_s;
    profile->blobfinder_s += impl_->profile_devices.blobfinder_s;
    profile->other_devices_s += impl_->profile_devices.other_s;
    ++profile->steps;
}

void Simulation::set_threads(int threads) {
    threads = std::max(1, threads);
    if (threads == this->threads()) return;
    impl_->pool = threads > 1 ? std::make_unique<WorkerPool>(threads) : nullptr;
}

int Simulation::threads() const { return impl_->pool ? impl_->pool->threads() : 1; }

void Simulation::set_profile(StepProfile* profile) { impl_->profile = profile; }

std::int64_t Simulation::step_index() const { return impl_->step; }
double Simulation::sim_time_s() const { return static_cast<double>(impl_->step) * impl_->world.time_step_s; }
EndReason Simulation::end_reason() const { return impl_->end; }
const SequentialUtility& Simulation::metric() const { return impl_->metric; }
const std::vector<Deposit>& Simulation::deposits() const { return impl_->deposits; }
const SimStepEvents& Simulation::last_step_events() const { return impl_->step_events; }
int Simulation::held_puck(int robot) const { return impl_->robots[static_cast<std::size_t>(robot)].held_puck; }
int Simulation::puck_holder(int puck) const {
    for (std::size_t i = 0; i < impl_->robots.size(); ++i)
        if (impl_->robots[i].held_puck == puck) return static_cast<int>(i);
    return -1;
}
const RobotReadings& Simulation::readings(int robot) const { return impl_->robots[static_cast<std::size_t>(robot)].readings; }
const RobotModel& Simulation::robot_model(int robot) const { return *impl_->robots[static_cast<std::size_t>(robot)].model; }
Pose2 Simulation::robot_pose(int robot) const { return Impl::pose_of(impl_->robots[static_cast<std::size_t>(robot)].body); }
Pose2 Simulation::puck_pose(int puck) const { return Impl::pose_of(impl_->pucks[static_cast<std::size_t>(puck)].body); }
PuckStatus Simulation::puck_status(int puck) const { return impl_->pucks[static_cast<std::size_t>(puck)].status; }
Colour Simulation::puck_colour(int puck) const { return impl_->pucks[static_cast<std::size_t>(puck)].colour; }
int Simulation::object_count() const { return static_cast<int>(impl_->objects.size()); }
Pose2 Simulation::object_pose(int object) const { return Impl::pose_of(impl_->objects[static_cast<std::size_t>(object)].body); }
int Simulation::object_kind(int object) const { return impl_->objects[static_cast<std::size_t>(object)].kind; }

std::uint64_t Simulation::state_hash() const {
    std::uint64_t h = kFnvOffsetBasis;
    auto mix_body = [&h](const b2Body* body) {
        const b2Vec2 p = body->GetPosition();
        const float a = body->GetAngle();
        h = fnv1a64_bytes(&p.x, sizeof p.x, h);
        h = fnv1a64_bytes(&p.y, sizeof p.y, h);
        h = fnv1a64_bytes(&a, sizeof a, h);
    };
    for (const auto& r : impl_->robots) mix_body(r.body);
    for (const auto& p : impl_->pucks) {
        mix_body(p.body);
        h = fnv1a64_bytes(&p.status, sizeof p.status, h);
    }
    for (const auto& o : impl_->objects) mix_body(o.body);  // none in most worlds: their hash is as before
    return h;
}

}  // namespace troupe
