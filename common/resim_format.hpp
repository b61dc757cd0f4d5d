// A re-simulation recording (`--record-format resim`, OUT/trial.trec): a
// trial kept as what cannot be computed again (the world, the seed, the
// algorithm and its parameters, and every input its driver gave the trial,
// step by step) rather than as the messages it sent. A reader rebuilds the
// messages (the same GEOMETRY, WORLD, STATUS, DATA, CMD and STATE, bit for
// bit, as `--record-format lcmlog` writes in process) by running the trial again with
// the same build, and checks, step by step, that the inputs it gives are the
// ones recorded, with the state's hash every kHashEverySteps steps: a
// recording replayed by a build that simulates differently is an error
// naming the step, never a silently different trial.
//
// The container is the compact format (compact_log.hpp), so its blocks,
// checksums and snapshot tables serve as they are:
//   <prefix>/RESIM        once, first: the header, JSON text (server/io/resim_recording.hpp)
//   <prefix>/RESIM_STEP   one per step k, a snapshot of the compact format (step, simulated time,
//                         Util_Final of k): the inputs given during step k - 1, in robot order
//   <prefix>/RESIM_END    at most once, last: inputs given after the last step (an end from outside,
//                         with the commands already taken for the step it cut short)
// This header is what the viewer needs to know of it: the viewer speaks the
// wire types only, and whoever opens a recording of this kind gives it a
// Resimulator that knows the Trial (troupe-view's main: tools/inprocess).
#pragma once

#include "compact_log.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace troupe::resim {

inline constexpr std::int64_t kHashEverySteps = 100;

// A re-simulation that diverged from its recording, or a recording it cannot replay.
struct ReplayError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// What a recording holds of a trial's inputs, for its re-simulation.
class RecordedInputs {
public:
    virtual ~RecordedInputs() = default;
    // The inputs recorded with step (given during step - 1); null when the recording has no such step.
    virtual const std::vector<std::uint8_t>* at_step(std::int64_t step) = 0;
    // The inputs given after the last step (RESIM_END); null when there are none.
    virtual const std::vector<std::uint8_t>* at_end() = 0;
    virtual std::int64_t last_step() const = 0;
};

// A trial played again: the events a recording of it in the other formats holds.
class Resimulation {
public:
    virtual ~Resimulation() = default;
    // Those from the WORLD of step up to the next WORLD (from the last: to the end; for step 0:
    // from the start, its GEOMETRY first), in order.
    virtual const std::vector<compact_log::Event>& events_at(std::int64_t step) = 0;
    // Every event of the trial, in order, as `--record-format lcmlog` would have written them.
    virtual void replay_all(const std::function<void(const compact_log::Event&)>& put) = 0;
};

// Makes a Resimulation from a recording's header (RESIM's bytes) and its inputs (which outlive it);
// where names the recording in errors. Throws ReplayError when it cannot be replayed here.
using Resimulator = std::function<std::unique_ptr<Resimulation>(const std::vector<std::uint8_t>& header, RecordedInputs& inputs,
                                                                 const std::string& where)>;

}  // namespace troupe::resim
