// Writing a re-simulation recording (common/resim_format.hpp): the header,
// the inputs of each step, and their byte form, which the recorder (in
// process, or troupe-server's) writes and the re-simulation
// (tools/inprocess/resim_playback.hpp) encodes again to compare.
//
// An input's bytes (one after another; a step's in robot order, InputJournal):
//   1 command   varint robot, forward_mps and turn_radps as IEEE doubles (little-endian),
//               u8 gripper action, varint length, the behaviour's name
//   2 detach    varint robot, varint length, the reason
//   3 scheduled varint length, the event's kind (a world event from outside: kept so that a
//               replay can say it cannot replay it)
//   4 ended     u8 TrialEnd
//   5 hash      the state's hash at the start of the step (Simulation::state_hash), u64
//               little-endian: every kHashEverySteps steps and at the end
// A recording costs the trial an encoding of its commands (a few dozen bytes a
// robot) and one event a step; the compact writer compresses on its own thread.
#pragma once

#include "channels.hpp"
#include "compact_log.hpp"
#include "resim_format.hpp"
#include "trial.hpp"
#include "trial_feed.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace troupe {

// What a re-simulation needs that is not an input: the header's JSON.
struct ResimHeader {
    std::string build;            // the build that recorded (TROUPE_VERSION and compiler); shown when a replay diverges
    std::string channel_prefix = std::string(kDefaultChannelPrefix);
    std::int64_t trial_id = 0;
    std::string world_file;       // as given to the trial
    std::string world_text;       // its text (a YAML world: it is loaded from this, its images from beside world_file)
    std::string world_hash;       // world_file_hash() of world_file (a Stage world is loaded from the file and must match)
    double time_limit_s = 0;      // the world's as run (an option may have set it); 0: the file's
    std::string world_digest;     // digest_of() the world as loaded: its floor plan and every shape the robots meet
    std::uint64_t seed = 0;
    std::string algorithm;
    std::string params_name;      // the parameter file ("" for the defaults)
    std::string params_text;      // its text
    TrialOptions options;
    FeedSchedule feed;
    int robots = 0;

    // The header of a trial of world, loaded from world_file, whose robots run troupe's algorithm with
    // the parameter file params_file ("" for the defaults): what the in-process engine and
    // troupe-server record alike (the caller sets the channel prefix, the trial id and the feed).
    // Throws std::runtime_error naming a file that cannot be read.
    static ResimHeader of_trial(const WorldDef& world, const std::string& world_file, std::uint64_t seed, const std::string& algorithm,
                                const std::string& params_file);

    // A digest of what a world is to the simulation (its GEOMETRY's bytes: arena, walls, the floor
    // plan's rectangles, obstacles, homes, pucks, robots), so that a world loaded again from its text
    // with a side file changed (a floor plan's image) is told apart from the recorded one.
    static std::string digest_of(const WorldDef& world);

    std::string to_json() const;
    // Throws resim::ReplayError naming where for a header this build cannot read.
    static ResimHeader from_json(const std::vector<std::uint8_t>& bytes, const std::string& where);
};

// This build's name, as a header records it.
std::string resim_build_name();

// The byte form of inputs, appended to out.
class InputBytes {
public:
    static void command(std::vector<std::uint8_t>& out, int robot, const RobotCommand& c, std::string_view behaviour);
    static void detach(std::vector<std::uint8_t>& out, int robot, std::string_view reason);
    static void scheduled(std::vector<std::uint8_t>& out, std::string_view kind);
    static void moved(std::vector<std::uint8_t>& out, std::string_view object, const Pose2& pose);
    static void ended(std::vector<std::uint8_t>& out, TrialEnd reason);
    static void hash(std::vector<std::uint8_t>& out, std::uint64_t state_hash);
    // The first input where two byte forms differ, as each says it, for errors
    // ("robot 2 command forward 0.1 m/s, ..."; "no input" where one has ended).
    static std::pair<std::string, std::string> first_difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b);
    // The first change from outside the bytes record (a world event scheduled, a robot or puck
    // moved), said in words; "" when there is none. A re-simulation cannot make such a change again.
    static std::string first_from_outside(const std::vector<std::uint8_t>& bytes);
    // The end reason the bytes record, if any.
    static bool ended_with(const std::vector<std::uint8_t>& bytes, TrialEnd& reason);
    // Gives trial the commands and detaches the bytes record, as they were given, up to their end
    // (an end from outside in the middle of a lock-step round, after some robots had answered);
    // true with reason when they record one.
    static bool give_until_end(const std::vector<std::uint8_t>& bytes, Trial& trial, TrialEnd& reason);
};

// Collects a trial's inputs step by step: what the recorder writes and the re-simulation compares.
// A step's inputs are in robot order (a robot's own in the order given), then the rest (scheduled
// events, moves from outside, an end) as given, then the hash. The order in which robots' commands
// reach a server is the network's, and changes nothing (each robot's command is its own). Events and
// moves from outside are kept so that a replay stops where they were given: it cannot make them again.
class InputJournal final : public TrialInputObserver, public TrialHook {
public:
    // Called with the step k and its inputs (those given during k - 1, and the hash of k when due)
    // at the start of every step, and once at the end (snapshot: whether the end's step had no start of its own).
    class Sink {
    public:
        virtual ~Sink() = default;
        virtual void step_inputs(const Trial& trial, std::int64_t step, const std::vector<std::uint8_t>& inputs) = 0;
        virtual void end_inputs(const Trial& trial, bool step_of_its_own, const std::vector<std::uint8_t>& inputs) = 0;
    };
    explicit InputJournal(Sink& sink) : sink_(sink) {}
    // Observes trial's inputs and steps; before its first step.
    void watch(Trial& trial);

    void command(int robot, const RobotCommand& c, std::string_view behaviour) override;
    void detach(int robot, std::string_view reason) override;
    void scheduled(const WorldEvent& event) override;
    void moved(std::string_view object, const Pose2& pose) override;
    void ended(TrialEnd reason) override;
    void pre_step(Trial& trial) override;
    void finished(Trial& trial) override;

private:
    struct Entry {
        int robot;  // INT_MAX: no robot's
        std::size_t from, to;  // its bytes in pending_
    };
    void noted(int robot, std::size_t from);
    // The step's inputs in their order, then the hash when given; clears what was pending.
    const std::vector<std::uint8_t>& take(const Trial* hash_of);

    Sink& sink_;
    std::vector<std::uint8_t> pending_, ordered_;
    std::vector<Entry> entries_;
    bool in_order_ = true;         // entries_ already by robot
    std::int64_t last_step_ = -1;  // the last step handed to the sink
};

// Records a trial for re-simulation into a compact file at path (OUT/trial.trec).
class ResimRecorder final : public InputJournal::Sink {
public:
    // Throws std::runtime_error when path cannot be written.
    ResimRecorder(const std::string& path, ResimHeader header);
    // From the trial's start on: before its first step.
    void watch(Trial& trial) { journal_.watch(trial); }

    void step_inputs(const Trial& trial, std::int64_t step, const std::vector<std::uint8_t>& inputs) override;
    void end_inputs(const Trial& trial, bool step_of_its_own, const std::vector<std::uint8_t>& inputs) override;

private:
    std::string step_channel_, end_channel_;
    compact_log::Writer writer_;
    InputJournal journal_;
};

}  // namespace troupe
