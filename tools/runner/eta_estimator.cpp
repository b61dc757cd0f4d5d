#include "eta_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <type_traits>

namespace troupe::run {

namespace {

// The mean of the lengths beyond done_s; nullopt when none is.
std::optional<double> mean_beyond(const std::vector<double>& lengths, double done_s) {
    double sum = 0;
    int n = 0;
    for (double l : lengths)
        if (l > done_s) {
            sum += l;
            ++n;
        }
    if (n == 0) return std::nullopt;
    return sum / n;
}

}  // namespace

EtaEstimator::EtaEstimator(int slots) : slots_(std::max(1, slots)) {}

double EtaEstimator::Cell::mean() const {
    double sum = 0;
    for (double l : lengths) sum += l;
    return lengths.empty() ? 0 : sum / static_cast<double>(lengths.size());
}

void EtaEstimator::add_length(const std::string& group, const std::string& world, const std::string& kind, double sim_time_s) {
    Cell& c = cells_[group];
    c.world = world;
    c.kind = kind;
    c.lengths.push_back(sim_time_s);
    world_lengths_[world].push_back(sim_time_s);
    all_lengths_.push_back(sim_time_s);
}

void EtaEstimator::set_area_per_robot(const std::string& group, double area_m2) {
    if (area_m2 > 0 && std::isfinite(area_m2)) area_per_robot_m2_[group] = area_m2;
}

double EtaEstimator::area_of(const std::string& group) const {
    const auto it = area_per_robot_m2_.find(group);
    return it != area_per_robot_m2_.end() ? it->second : 0.0;
}

std::vector<double> EtaEstimator::scaled_lengths(const std::string& group, const std::string& world, const std::string& kind) const {
    std::vector<double> out;
    if (kind.empty()) return out;
    // This world's cells' means by kind, once: the ratios below are then one pass over the cells
    // (an experiment of many cells redraws its line with as many waiting trials).
    std::multimap<std::string, double> here_by_kind;
    for (const auto& [name_here, here] : cells_)
        if (here.world == world && !here.lengths.empty()) here_by_kind.emplace(here.kind, here.mean());
    // By other world: how much longer this world's trials are than its, kind for kind (sum, kinds).
    std::map<std::string, std::pair<double, int>> ratios;
    auto ratio_to = [&](const std::string& other_world) -> const std::pair<double, int>& {
        const auto it = ratios.find(other_world);
        if (it != ratios.end()) return it->second;
        std::pair<double, int> r{0, 0};
        for (const auto& [name_there, there] : cells_) {
            if (there.world != other_world || there.lengths.empty()) continue;
            const double there_mean = there.mean();
            if (there_mean <= 0) continue;
            const auto [from, to] = here_by_kind.equal_range(there.kind);
            for (auto h = from; h != to; ++h) {
                r.first += h->second / there_mean;
                ++r.second;
            }
        }
        return ratios.emplace(other_world, r).first->second;
    };
    for (const auto& [name, other] : cells_) {
        if (other.kind != kind || other.world == world || other.lengths.empty()) continue;
        const auto [ratio_sum, kinds] = ratio_to(other.world);
        if (kinds == 0) {
            // No kind run in both worlds yet: scaled by the area each robot searches.
            const double here = area_of(group), there = area_of(name);
            if (here > 0 && there > 0)
                for (double l : other.lengths) out.push_back(l * here / there);
            continue;
        }
        for (double l : other.lengths) out.push_back(l * ratio_sum / kinds);
    }
    return out;
}

void EtaEstimator::add_earlier(const std::string& group, const std::string& world, const std::string& kind, double sim_time_s,
                               double wall_time_s) {
    if (sim_time_s <= 0) return;
    add_length(group, world, kind, sim_time_s);
    if (wall_time_s > 0) {
        speed_earlier_[group].sim_s += sim_time_s;
        speed_earlier_[group].wall_s += wall_time_s;
        all_earlier_.sim_s += sim_time_s;
        all_earlier_.wall_s += wall_time_s;
    }
}

void EtaEstimator::add_finished(const std::string& group, const std::string& world, const std::string& kind, double sim_time_s,
                                double wall_time_s, bool ok) {
    if (sim_time_s < 0) sim_time_s = 0;
    finished_work_s_ += sim_time_s;
    if (ok && sim_time_s > 0) add_length(group, world, kind, sim_time_s);
    if (sim_time_s > 0 && wall_time_s > 0) {
        speed_now_[group].sim_s += sim_time_s;
        speed_now_[group].wall_s += wall_time_s;
        world_speed_now_[world].sim_s += sim_time_s;
        world_speed_now_[world].wall_s += wall_time_s;
        all_now_.sim_s += sim_time_s;
        all_now_.wall_s += wall_time_s;
    }
}

std::optional<double> EtaEstimator::expected_length_s(const TrialWork& trial) const {
    const double done_s = trial.sim_done_s;
    std::optional<double> length;
    if (trial.known_length_s > done_s) length = trial.known_length_s;
    if (!length) {
        const auto cell = cells_.find(trial.group);
        length = cell != cells_.end() ? mean_beyond(cell->second.lengths, done_s) : mean_beyond(scaled_lengths(trial.group, trial.world, trial.kind), done_s);
    }
    if (const auto it = world_lengths_.find(trial.world); !length && it != world_lengths_.end()) length = mean_beyond(it->second, done_s);
    if (!length) length = mean_beyond(all_lengths_, done_s);
    // Longer than every trial seen: as long again as it has run (a trial that has
    // lasted t is, with nothing else known, as likely to end before 2t as after).
    if (!length && done_s > 0) length = 2 * done_s;
    if (length && trial.time_limit_s > 0) length = std::min(*length, trial.time_limit_s);
    if (length) length = std::max(*length, done_s);
    return length;
}

std::optional<double> EtaEstimator::speed(const TrialWork& trial, const std::vector<TrialWork>& running) const {
    auto find = [](const std::map<std::string, Sample>& by, const std::string& name) {
        const auto it = by.find(name);
        return it != by.end() ? it->second : Sample{0, 0};
    };
    Sample group_now = find(speed_now_, trial.group), world_now = find(world_speed_now_, trial.world), all_now = all_now_;
    for (const TrialWork& r : running) {
        if (r.sim_done_s <= 0 || r.wall_elapsed_s <= 0) continue;
        for (Sample* s : {&group_now, &world_now, &all_now}) {
            if ((s == &group_now && r.group != trial.group) || (s == &world_now && r.world != trial.world)) continue;
            s->sim_s += r.sim_done_s;
            s->wall_s += r.wall_elapsed_s;
        }
    }
    for (const Sample& s : {group_now, find(speed_earlier_, trial.group), world_now, all_now, all_earlier_})
        if (s.sim_s > 0 && s.wall_s > 0) return s.sim_s / s.wall_s;
    return std::nullopt;
}

EtaEstimate EtaEstimator::estimate(const std::vector<TrialWork>& running, const std::vector<TrialWork>& waiting) const {
    EtaEstimate out;
    out.work_done_s = finished_work_s_;
    // The slots' ends, earliest first; free slots end now.
    std::priority_queue<double, std::vector<double>, std::greater<>> ends;
    // The running trials' expected lengths stand for their group's and world's unfinished trials.
    std::map<std::string, std::vector<double>> group_expected, world_expected;
    bool known = true;
    for (const TrialWork& r : running) {
        out.work_done_s += r.sim_done_s;
        const std::optional<double> length = expected_length_s(r);
        // Its own speed once it shows one, else its group's.
        const std::optional<double> v = r.sim_done_s > 0 && r.wall_elapsed_s > 0 ? std::optional<double>(r.sim_done_s / r.wall_elapsed_s)
                                                                                 : speed(r, running);
        if (!length || !v) {
            known = false;
            continue;
        }
        group_expected[r.group].push_back(*length);
        world_expected[r.world].push_back(*length);
        out.work_left_s += *length - r.sim_done_s;
        ends.push((*length - r.sim_done_s) / *v);
    }
    auto mean_of = [](std::vector<double> finished, const std::map<std::string, std::vector<double>>& expected,
                      const std::string& name) -> std::optional<double> {
        if (const auto it = expected.find(name); it != expected.end()) finished.insert(finished.end(), it->second.begin(), it->second.end());
        return mean_beyond(finished, 0);
    };
    auto lengths_of = [](const auto& by, const std::string& name) {
        const auto it = by.find(name);
        return it != by.end() ? it->second : typename std::decay_t<decltype(by)>::mapped_type{};
    };
    while (static_cast<int>(ends.size()) < slots_) ends.push(0.0);
    for (const TrialWork& w : waiting) {
        std::optional<double> length;
        if (w.known_length_s > 0) length = w.known_length_s;
        if (!length) length = mean_of(lengths_of(cells_, w.group).lengths, group_expected, w.group);
        if (!length) length = mean_beyond(scaled_lengths(w.group, w.world, w.kind), 0);
        if (!length) length = mean_of(lengths_of(world_lengths_, w.world), world_expected, w.world);
        if (!length) length = mean_beyond(all_lengths_, 0);
        if (length && w.time_limit_s > 0) length = std::min(*length, w.time_limit_s);
        const std::optional<double> v = speed(w, running);
        if (!length || !v) {
            known = false;
            continue;
        }
        out.work_left_s += *length;
        const double start = ends.top();
        ends.pop();
        ends.push(start + *length / *v);
    }
    double last = 0;
    while (!ends.empty()) {
        last = std::max(last, ends.top());
        ends.pop();
    }
    out.remaining_wall_s = known ? last : -1;
    return out;
}

}  // namespace troupe::run
