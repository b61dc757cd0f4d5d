#include "resim_playback.hpp"

#include "results_writer.hpp"
#include "stage_world.hpp"
#include "world_loader.hpp"

#include <algorithm>
#include <stdexcept>

namespace troupe {

namespace {

// The run's events, kept while wanted, with where each WORLD is.
class MemorySink final : public EventSink {
public:
    bool on = false;
    std::vector<compact_log::Event> events;
    std::vector<std::pair<std::int64_t, std::size_t>> worlds;  // (step, index in events), in order

    bool wanted() const override { return on; }
    void write_raw(const std::string& channel, const void* data, std::size_t size, std::int64_t timestamp_us,
                   const compact_log::EventHint& hint) override {
        if (!on) return;
        const auto* p = static_cast<const std::uint8_t*>(data);
        events.push_back({channel, timestamp_us, std::vector<std::uint8_t>(p, p + size)});
        if (hint.snapshot) worlds.emplace_back(hint.step, events.size() - 1);
    }
    void clear() {
        events.clear();
        worlds.clear();
    }
    // Drops the events before the one at index.
    void drop_before(std::size_t index) {
        events.erase(events.begin(), events.begin() + static_cast<std::ptrdiff_t>(index));
        std::erase_if(worlds, [&](const auto& w) { return w.second < index; });
        for (auto& w : worlds) w.second -= index;
    }
    const std::pair<std::int64_t, std::size_t>* world_of(std::int64_t step) const {
        for (const auto& w : worlds)
            if (w.first == step) return &w;
        return nullptr;
    }
};

// Compares the re-simulation's inputs with the recorded ones, step by step.
class InputCheck final : public InputJournal::Sink {
public:
    InputCheck(resim::RecordedInputs& inputs, const std::string& where, const std::string& recorded_by)
        : inputs_(inputs), where_(where), recorded_by_(recorded_by) {}

    void step_inputs(const Trial&, std::int64_t step, const std::vector<std::uint8_t>& got) override {
        compare(step, step - 1, inputs_.at_step(step), got);
    }
    void end_inputs(const Trial& trial, bool step_of_its_own, const std::vector<std::uint8_t>& got) override {
        // Without a step of its own, the end's inputs were given during the step it cut short.
        const std::int64_t k = trial.step_index();
        compare(k, step_of_its_own ? k - 1 : k, step_of_its_own ? inputs_.at_step(k) : inputs_.at_end(), got);
    }

private:
    // given_during: the step during which the recorded inputs were given (-1: before the first).
    void compare(std::int64_t step, std::int64_t given_during, const std::vector<std::uint8_t>* recorded,
                 const std::vector<std::uint8_t>& got) const {
        if (recorded == nullptr) {
            if (step <= inputs_.last_step())
                throw resim::ReplayError(where_ + ": the recording has no inputs for step " + std::to_string(step) +
                                         ", which the re-simulation reached (a damaged recording, or one of another trial)");
            return;  // past the end of a recording cut short: nothing to compare
        }
        if (*recorded == got) return;
        // A step is shown with the inputs given during it: the last one a replay shows is the one before the change.
        if (const std::string outside = InputBytes::first_from_outside(*recorded); !outside.empty())
            throw resim::ReplayError(where_ + ": the recorded trial was changed from outside " +
                                     (given_during < 0 ? std::string("before its first step") : "during step " + std::to_string(given_during)) +
                                     " (" + outside + "), which a re-simulation cannot do again: " +
                                     (given_during < 1 ? std::string("none of its steps replays")
                                                       : "it replays up to step " + std::to_string(given_during - 1)) +
                                     "; a compact recording keeps such a trial whole");
        const auto [was, is] = InputBytes::first_difference(*recorded, got);
        throw resim::ReplayError(where_ + ": the re-simulation diverged from the recording at step " + std::to_string(step) +
                                 " (in the inputs given during step " + std::to_string(given_during) + " or the state of step " +
                                 std::to_string(step) + "): recorded " + was + "; re-simulated " + is + " (recorded by " + recorded_by_ +
                                 "; this is " + resim_build_name() + ")");
    }

    resim::RecordedInputs& inputs_;
    const std::string& where_;
    const std::string& recorded_by_;
};

}  // namespace

struct ResimPlayback::Run {
    MemorySink sink;
    InProcessTrial trial;
    TrialRecorder recorder;
    InputCheck check;
    InputJournal journal;

    Run(const ResimHeader& h, const WorldDef& world, const client::ControllerParams& params, resim::RecordedInputs& inputs,
        const std::string& where)
        : trial(world, h.algorithm, h.seed, params, h.options), recorder(sink, h.channel_prefix, h.trial_id, h.feed),
          check(inputs, where, h.build), journal(check) {
        trial.record(recorder);
        journal.watch(trial.trial());
    }
    bool begun = false;  // its step 0 taken (or its end before it): a run not begun can serve any step
    std::int64_t step() const { return trial.trial().step_index(); }
    bool finished() const { return trial.trial().finished(); }
};

ResimPlayback::ResimPlayback(ResimHeader header, resim::RecordedInputs& inputs, std::string where)
    : header_(std::move(header)), inputs_(inputs), where_(std::move(where)) {
    if (header_.algorithm.empty())
        throw resim::ReplayError(where_ + ": the recording names no algorithm (robots driven from outside), which a re-simulation cannot replay yet");
    if (header_.feed.snapshot_every < 0 || header_.feed.status_every < 0)
        throw resim::ReplayError(where_ + ": the recording's feed schedule is out of range");
    try {
        if (is_stage_world_path(header_.world_file)) {
            if (world_file_hash(header_.world_file) != header_.world_hash)
                throw resim::ReplayError(where_ + ": the Stage world " + header_.world_file +
                                         " is not the one recorded (it is missing or its digest differs); a Stage world is read from its file");
            world_ = load_world_file(header_.world_file);
        } else {
            world_ = load_world_text(header_.world_text, header_.world_file);
        }
        if (header_.time_limit_s > 0) world_.time_limit_s = header_.time_limit_s;
        if (!header_.params_name.empty()) params_ = client::load_params_text(header_.params_text, header_.params_name);
    } catch (const resim::ReplayError&) {
        throw;
    } catch (const std::exception& e) {
        throw resim::ReplayError(where_ + ": the recorded trial cannot be set up again: " + e.what());
    }
    if (ResimHeader::digest_of(world_) != header_.world_digest)
        throw resim::ReplayError(where_ + ": the world loaded again from " + header_.world_file +
                                 " is not the one recorded (a file it reads, such as a floor plan's image, has changed)");
    if (static_cast<int>(world_.robots.size()) != header_.robots)
        throw resim::ReplayError(where_ + ": the recorded world has " + std::to_string(header_.robots) + " robots, the world loaded again " +
                                 std::to_string(world_.robots.size()));
    restart();  // an unknown algorithm is an error now, not at the first seek
}

ResimPlayback::~ResimPlayback() = default;

void ResimPlayback::restart() {
    run_.reset();
    try {
        run_ = std::make_unique<Run>(header_, world_, params_, inputs_, where_);
    } catch (const std::exception& e) {  // an algorithm this build has not, parameters it refuses
        throw resim::ReplayError(where_ + ": the recorded trial cannot be started again: " + e.what());
    }
}

void ResimPlayback::begin() {
    run_->begun = true;
    // A trial ended before its first step (its robots never came) was never started.
    TrialEnd reason{};
    if (const auto* first = inputs_.at_step(0); first != nullptr && InputBytes::ended_with(*first, reason)) {
        run_->trial.trial().end(reason);
        return;
    }
    run_->trial.trial().start();
}

void ResimPlayback::step_once() {
    Run& r = *run_;
    r.begun = true;  // a step starts the trial, as InProcessTrial::step does
    if (r.finished()) return;
    // The recorded trial was ended from outside at this step (a signal, a timeout, the supervisor): so
    // is this one, with what its robots had answered by then (over LCM, some may have, mid-round).
    if (r.step() == inputs_.last_step()) {
        TrialEnd reason{};
        if (const auto* end = inputs_.at_end(); end != nullptr && InputBytes::ended_with(*end, reason)) {
            InputBytes::give_until_end(*end, r.trial.trial(), reason);
            r.trial.trial().end(reason);
            return;
        }
    }
    if (r.step() >= inputs_.last_step()) return;  // a recording cut short: nothing recorded past its last step
    r.trial.step();
}

const std::vector<compact_log::Event>& ResimPlayback::events_at(std::int64_t k) {
    try {
        if (k < 0 || k > inputs_.last_step()) throw resim::ReplayError(where_ + ": no step " + std::to_string(k) + " in the recording");
        if (run_ == nullptr || run_->sink.world_of(k) == nullptr) {
            // The run made at opening (or after a seek back) is used as it is; one that has passed
            // step k without keeping its events starts again.
            if (run_ == nullptr || (run_->begun && run_->step() >= k)) restart();
            Run& r = *run_;
            r.sink.on = false;
            while (r.step() + 1 < k && !r.finished()) step_once();
            r.sink.clear();
            r.sink.on = true;
            if (!r.begun) begin();
            if (k > 0) step_once();
            if (r.sink.world_of(k) == nullptr)
                throw resim::ReplayError(where_ + ": the re-simulation ended at step " + std::to_string(r.step()) + ", before step " +
                                         std::to_string(k) + " of the recording");
        }
        Run& r = *run_;
        r.sink.drop_before(k == 0 ? 0 : r.sink.world_of(k)->second);  // step 0's: from the start (its GEOMETRY)
        // The group ends where the next step's WORLD begins, or with the trial.
        auto next = [&] { return r.sink.worlds.size() > 1 ? &r.sink.worlds[1] : nullptr; };
        while (next() == nullptr && !r.finished() && r.step() < inputs_.last_step()) step_once();
        if (next() == nullptr && !r.finished()) step_once();  // at the last step: its end, when it was ended from outside
        const std::size_t end = next() != nullptr ? next()->second : r.sink.events.size();
        group_.assign(r.sink.events.begin(), r.sink.events.begin() + static_cast<std::ptrdiff_t>(end));
        return group_;
    } catch (...) {
        run_.reset();  // a run that threw midway is in no known state
        throw;
    }
}

void ResimPlayback::replay_all(const std::function<void(const compact_log::Event&)>& put) {
    try {
        if (run_ == nullptr || run_->begun) restart();
        Run& r = *run_;
        r.sink.on = true;
        begin();
        while (true) {
            for (const compact_log::Event& e : r.sink.events) put(e);
            r.sink.clear();
            const std::int64_t before = r.step();
            const bool was_finished = r.finished();
            step_once();
            if (was_finished || (r.step() == before && !r.finished())) break;
        }
        for (const compact_log::Event& e : r.sink.events) put(e);
        r.sink.clear();
        run_.reset();
    } catch (...) {
        run_.reset();
        throw;
    }
}

resim::Resimulator resimulator() {
    return [](const std::vector<std::uint8_t>& header, resim::RecordedInputs& inputs, const std::string& where) {
        return std::make_unique<ResimPlayback>(ResimHeader::from_json(header, where), inputs, where);
    };
}

}  // namespace troupe
