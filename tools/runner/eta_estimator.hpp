// How long an experiment still has to run, from the work it has left rather
// than the trials: trials of one experiment differ in length by ten times and
// more (a trial ends when its pucks are home), so a count of trials says
// little once the short ones are done and long ones are left.
//
// The model (docs/EXPERIMENTS.md, "Progress"):
//   - Work is simulated time. A trial an earlier run ran already (the same
//     key in another results folder: results are deterministic) is as long
//     as it was then. Otherwise a running trial's expected length is the mean
//     length of the finished trials of its group (world, algorithm,
//     parameters, team: a cell) that ran longer than it has run so far;
//     failing that (a cell not seen yet), of the finished trials of its kind
//     (the cell but for the world) in other worlds, each scaled by how much
//     longer its world's trials are than theirs in the kinds both have run,
//     or, where no kind has run in both, by how much more arena each robot
//     has to search (set_area_per_robot: a random search for the pucks takes
//     time in proportion to the area each robot must cover);
//     failing that, of its world's; failing that, of every finished trial;
//     failing that (it has outrun them all) twice what it has run; never past
//     its time limit. A waiting trial's is the mean over its group's finished
//     trials and the expected lengths of its running ones; failing that, the
//     scaled trials of its kind; failing that, the same as for its group over
//     its world's; failing that, over every finished trial.
//     Finished trials are this run's and those an earlier run left (a resumed
//     experiment's).
//   - Speed is simulated seconds per wall-clock second of one trial in its
//     slot: a running trial's own; of its group's trials so far (finished and
//     running); else an earlier run's of its group; else its world's this
//     run; else of all this run; else of all the earlier run's.
//   - The remaining wall-clock time is the end of a schedule: each running
//     trial in its slot until its expected end, then each waiting trial, in
//     order, in the slot that frees first. So a tail of long trials side by
//     side counts as long as the longest, not as their sum over the slots.
// No clock and no files here: the runner tells it what it sees.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace troupe::run {

// A trial still to run or running.
struct TrialWork {
    std::string group;          // trials expected alike in length (the runner's cell)
    std::string world;          // trials expected nearer alike than the rest (the world's)
    std::string kind;           // the group but for the world (algorithm, parameters, ...); "" = none
    double time_limit_s = 0;    // simulated; 0 = none known
    double sim_done_s = 0;      // simulated time it has run; 0 while waiting
    double wall_elapsed_s = 0;  // wall-clock time since it started; 0 while waiting
    double known_length_s = 0;  // simulated; the same trial's length in an earlier run (results are deterministic); 0 = unknown
};

struct EtaEstimate {
    double remaining_wall_s = -1;  // -1: no estimate yet (no trial finished, none with progress)
    double work_done_s = 0;        // simulated seconds done, by finished and running trials of this run
    double work_left_s = 0;        // expected simulated seconds left
    // Of this run's work, the part done (0..1); -1 with no estimate.
    double fraction_done() const {
        return remaining_wall_s < 0 || work_done_s + work_left_s <= 0 ? -1 : work_done_s / (work_done_s + work_left_s);
    }
};

class EtaEstimator {
public:
    explicit EtaEstimator(int slots);

    // A trial an earlier run finished (its length counts; its speed only where this run has none).
    void add_earlier(const std::string& group, const std::string& world, const std::string& kind, double sim_time_s, double wall_time_s);
    // A trial this run finished (failed ones too: their time was spent, but
    // their length says nothing of the others').
    void add_finished(const std::string& group, const std::string& world, const std::string& kind, double sim_time_s, double wall_time_s,
                      bool ok);

    // The arena's area per robot of a group's trials, m² (0: unknown), for scaling one world's
    // lengths to another's before any kind has run in both. Before the first estimate.
    void set_area_per_robot(const std::string& group, double area_m2);

    // The expected total simulated length of a running trial that has run its sim_done_s.
    std::optional<double> expected_length_s(const TrialWork& trial) const;
    // Simulated seconds per wall second of one trial like this one; nullopt when nothing is known.
    std::optional<double> speed(const TrialWork& trial, const std::vector<TrialWork>& running) const;

    // running: the trials in their slots now; waiting: the rest, in the order they will start.
    EtaEstimate estimate(const std::vector<TrialWork>& running, const std::vector<TrialWork>& waiting) const;

private:
    struct Sample {
        double sim_s, wall_s;
    };
    int slots_;
    struct Cell {
        std::string world, kind;
        std::vector<double> lengths;
        double mean() const;
    };
    void add_length(const std::string& group, const std::string& world, const std::string& kind, double sim_time_s);
    // A cell not seen yet: the lengths of its kind in other worlds, scaled to its world.
    std::vector<double> scaled_lengths(const std::string& group, const std::string& world, const std::string& kind) const;
    double area_of(const std::string& group) const;

    std::map<std::string, Cell> cells_;                     // ok trials' lengths by group, earlier and now
    std::map<std::string, double> area_per_robot_m2_;       // by group
    std::map<std::string, std::vector<double>> world_lengths_;  // and by world
    std::vector<double> all_lengths_;
    std::map<std::string, Sample> speed_now_, speed_earlier_, world_speed_now_;  // summed by group, by world
    Sample all_now_{0, 0}, all_earlier_{0, 0};
    double finished_work_s_ = 0;  // this run's finished trials' simulated time
};

}  // namespace troupe::run
