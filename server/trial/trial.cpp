#include "trial.hpp"

#include <charconv>

namespace troupe {

namespace {
constexpr std::string_view kPuckPrefix = "puck:";
}  // namespace

std::string puck_object_name(int puck) { return std::string(kPuckPrefix) + std::to_string(puck); }

std::optional<int> puck_of_object_name(std::string_view object) {
    if (!object.starts_with(kPuckPrefix)) return std::nullopt;
    const std::string_view digits = object.substr(kPuckPrefix.size());
    int index = -1;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
    const bool whole = !digits.empty() && digits.front() != '-' && error == std::errc{} && end == digits.data() + digits.size();
    return whole ? index : -1;
}

std::string_view name_of(TrialEnd end) {
    switch (end) {
        case TrialEnd::Running: return "running";
        case TrialEnd::AllPucksHome: return "all_pucks_home";
        case TrialEnd::TimeLimit: return "time_limit";
        case TrialEnd::Supervisor: return "supervisor";
        case TrialEnd::Interrupted: return "signal";
        case TrialEnd::NoRobots: return "no_robots";
    }
    return "running";
}

std::string_view status_of(TrialEnd end) {
    switch (end) {
        case TrialEnd::Running: return "running";
        case TrialEnd::AllPucksHome: return "done";
        case TrialEnd::TimeLimit: return "truncated";
        case TrialEnd::Supervisor: return "ended";
        case TrialEnd::Interrupted:
        case TrialEnd::NoRobots: return "interrupted";
    }
    return "running";
}

Trial::Trial(const WorldDef& world, std::uint64_t seed, TrialOptions options)
    : sim_(world, seed), seed_(seed), stats_(std::move(options)), events_(world.events, seed),
      behaviours_(static_cast<std::size_t>(sim_.robot_count())) {
    hooks_.push_back(&stats_);
    hooks_.push_back(&events_);
}

void Trial::schedule(WorldEvent event) {
    for (TrialInputObserver* o : input_observers_) o->scheduled(event);
    events_.schedule(std::move(event), started_ ? step_index() + 1 : 0);
}

bool Trial::move_robot(int robot, const Pose2& pose) {
    if (!sim_.set_robot_pose(robot, pose)) return false;
    for (TrialInputObserver* o : input_observers_) o->moved(sim_.world().robots[static_cast<std::size_t>(robot)].name, pose);
    return true;
}

bool Trial::move_puck(int puck, const Pose2& pose) {
    if (!sim_.set_puck_pose(puck, pose)) return false;
    for (TrialInputObserver* o : input_observers_) o->moved(puck_object_name(puck), pose);
    return true;
}

const std::string& Trial::behaviour(int robot) const {
    static const std::string failed = "failed", none;
    if (static_cast<std::size_t>(robot) >= behaviours_.size()) return none;
    return sim_.robot_enabled(robot) ? behaviours_[static_cast<std::size_t>(robot)] : failed;
}

void Trial::add_hook(TrialHook& hook) { hooks_.push_back(&hook); }

void Trial::start() {
    if (started_) return;
    started_ = true;
    for (TrialHook* h : hooks_) h->pre_step(*this);
}

bool Trial::set_command(int robot, const RobotCommand& command, std::string_view behaviour) {
    for (TrialInputObserver* o : input_observers_) o->command(robot, command, behaviour);
    if (behaviours_.size() < static_cast<std::size_t>(sim_.robot_count())) behaviours_.resize(static_cast<std::size_t>(sim_.robot_count()));
    std::string& name = behaviours_[static_cast<std::size_t>(robot)];
    if (name != behaviour) name.assign(behaviour);
    return sim_.set_command(robot, command);
}

void Trial::note_detach(int robot, std::string_view reason) {
    for (TrialInputObserver* o : input_observers_) o->detach(robot, reason);
    if (behaviours_.size() < static_cast<std::size_t>(sim_.robot_count())) behaviours_.resize(static_cast<std::size_t>(sim_.robot_count()));
    sim_.set_command(robot, RobotCommand{});
    behaviours_[static_cast<std::size_t>(robot)].clear();
    step_events_.detaches.push_back({robot, std::string(reason)});
}

void Trial::step() {
    if (finished()) return;
    start();
    const std::int64_t k = sim_.step_index();
    const std::size_t deposits_before = sim_.deposits().size();
    sim_.step();
    const SimStepEvents& e = sim_.last_step_events();
    step_events_.step = k;
    step_events_.grasps = e.grasps;
    step_events_.releases = e.releases;
    step_events_.deposits = std::span<const Deposit>(sim_.deposits()).subspan(deposits_before);
    step_events_.world_events = events_.applied_at(k);
    for (TrialHook* h : hooks_) h->post_step(*this, step_events_);
    step_events_.detaches.clear();
    if (sim_.finished())
        end_ = sim_.end_reason() == EndReason::AllPucksHome ? TrialEnd::AllPucksHome : TrialEnd::TimeLimit;
    if (finished()) run_finished_hooks();
    else
        for (TrialHook* h : hooks_) h->pre_step(*this);
}

void Trial::end(TrialEnd reason) {
    if (finished() || reason == TrialEnd::Running) return;
    for (TrialInputObserver* o : input_observers_) o->ended(reason);
    end_ = reason;
    run_finished_hooks();
}

void Trial::run_finished_hooks() {
    if (finished_hooks_run_) return;
    finished_hooks_run_ = true;
    for (TrialHook* h : hooks_) h->finished(*this);
}

}  // namespace troupe
