// Playing a re-simulation recording (common/resim_format.hpp): the trial of
// its header run again in this process, with the same controllers, recorded
// by a TrialRecorder into memory rather than a file, so that its events are
// those `--record-format lcmlog` writes, bit for bit. Every step's inputs are
// compared with the recorded ones as they are given; the first difference is
// a resim::ReplayError naming the step and both builds.
//
// Steps are taken forward only: a step at or after the one reached costs the
// steps between (nothing is encoded on the way), an earlier one starts the
// trial again (a 60,000-step env1 trial: about a second to its end).
#pragma once

#include "event_log.hpp"
#include "inprocess_trial.hpp"
#include "resim_format.hpp"
#include "resim_recording.hpp"

#include <memory>
#include <string>
#include <vector>

namespace troupe {

class ResimPlayback final : public resim::Resimulation {
public:
    // Throws resim::ReplayError when the world, the parameters or the algorithm cannot be had here.
    ResimPlayback(ResimHeader header, resim::RecordedInputs& inputs, std::string where);
    ~ResimPlayback() override;

    const std::vector<compact_log::Event>& events_at(std::int64_t step) override;
    void replay_all(const std::function<void(const compact_log::Event&)>& put) override;

private:
    struct Run;
    void restart();
    void begin();      // the run's step 0 (or the end it had before it)
    void step_once();  // one step of the run, checked

    ResimHeader header_;
    resim::RecordedInputs& inputs_;
    std::string where_;
    WorldDef world_;
    client::ControllerParams params_;
    std::unique_ptr<Run> run_;
    std::vector<compact_log::Event> group_;  // events_at()'s answer
};

// The resim::Resimulator troupe-view gives its recordings' index.
resim::Resimulator resimulator();

}  // namespace troupe
