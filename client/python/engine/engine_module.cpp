// troupe_engine: the in-process trial library as a Python extension module.
//
// A thin layer over InProcessTrial (tools/inprocess) and the runner's world
// loading (tools/runner): everything a trial does is the C++ trial's, so a
// trial stepped from Python ends in the state a trial of troupe-run --engine
// inprocess or one over LCM ends in, for the same seed and commands. The
// readings Python sees are the wire's (robot_data_t: its types and its
// rounding), taken either as LCM-encoded bytes, which the SDK turns into its
// Readings (client/python/troupe/devices.py), or copied into numpy arrays the
// caller owns (the fill_* methods; no allocation per step). Commands go in
// as a robot process sends them (robot_cmd_t). The Python side of the module
// is client/python/troupe/engine.py; docs/PYTHON.md describes both.
//
// Python exceptions, never a crash: a bad world file or parameter is a
// ValueError naming it, a robot index out of range an IndexError, an array
// of the wrong type or shape a ValueError saying what was expected.
#include "experiment.hpp"
#include "inprocess_trial.hpp"
#include "params.hpp"
#include "results_writer.hpp"
#include "trial_picture.hpp"
#include "trial_runner.hpp"
#include "world_loader.hpp"
#include "worker_pool.hpp"

#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <exception>
#include <utility>
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <span>
#include <string>
#include <vector>

#include <unistd.h>

namespace py = pybind11;

namespace troupe::python {
namespace {

// A world as a trial of an experiment runs it: the file with the team size,
// time limit, events, reading settings and layout the experiment gives.
struct World {
    run::TrialSpec spec;  // what it was made from (world path, robots, settings, ...)
    std::shared_ptr<const WorldDef> def;
    std::vector<std::string> robot_names;
};

World load_world(const run::TrialSpec& spec) {
    World w;
    w.spec = spec;
    try {
        w.def = std::make_shared<const WorldDef>(run::world_of(spec, w.robot_names));
    } catch (const py::error_already_set&) {
        throw;
    } catch (const std::exception& e) {
        throw py::value_error(spec.world + ": " + e.what());
    }
    w.robot_names.clear();
    for (const RobotDef& r : w.def->robots) w.robot_names.push_back(r.name);
    return w;
}

run::TrialSpec spec_of(const std::string& path, int robots, double time_limit_s, const std::vector<std::pair<std::string, double>>& settings,
                       const std::string& events_yaml, std::int64_t layout) {
    run::TrialSpec spec;
    spec.world = path;
    spec.robots = robots;
    spec.time_limit_s = time_limit_s;
    spec.events_yaml = events_yaml;
    spec.layout = layout;
    if (robots < 0) throw py::value_error("robots must be 0 (the world's own) or more, not " + std::to_string(robots));
    if (time_limit_s < 0 || !std::isfinite(time_limit_s)) throw py::value_error("time_limit_s must be 0 (the world's own) or a positive number of seconds");
    for (const auto& [key, value] : settings) {
        if (const std::string why = run::check_setting(key, value); !why.empty()) throw py::value_error("setting " + key + ": " + why);
        spec.settings.push_back({key, value});
    }
    return spec;
}

// A caller's array, checked: its element format, its shape and C order. The view is the
// caller's to keep while it uses the pointer (data() below); inputs need not be writable.
template <class T>
py::buffer_info checked(py::buffer& b, const char* what, std::initializer_list<py::ssize_t> shape, bool writable) {
    py::buffer_info info = b.request(writable);
    if (info.format != py::format_descriptor<T>::format() || info.itemsize != static_cast<py::ssize_t>(sizeof(T)))
        throw py::value_error(std::string(what) + ": expected a C-ordered array of " + py::format_descriptor<T>::format() +
                              " (" + std::to_string(sizeof(T)) + "-byte) elements, got format '" + info.format + "'");
    bool ok = info.ndim == static_cast<py::ssize_t>(shape.size());
    py::ssize_t stride = static_cast<py::ssize_t>(sizeof(T));
    std::size_t k = shape.size();
    for (auto it = std::rbegin(shape); ok && it != std::rend(shape); ++it) {
        --k;
        ok = info.shape[k] == *it && (info.shape[k] <= 1 || info.strides[k] == stride);
        stride *= *it;
    }
    if (!ok) {
        std::string want, got;
        for (py::ssize_t s : shape) want += (want.empty() ? "" : ", ") + std::to_string(s);
        for (py::ssize_t s : info.shape) got += (got.empty() ? "" : ", ") + std::to_string(s);
        throw py::value_error(std::string(what) + ": expected a C-ordered array of shape (" + want + "), got (" + got + ")");
    }
    return info;
}
template <class T>
T* data(py::buffer_info& info) { return static_cast<T*>(info.ptr); }

// Deposits as Python sees them: one dict each, in the given order.
py::list deposit_dicts(std::span<const Deposit> deposits) {
    py::list out;
    for (const Deposit& d : deposits)
        out.append(py::dict(py::arg("step") = d.step, py::arg("robot") = d.robot, py::arg("puck") = d.puck,
                            py::arg("colour") = std::string(name_of(d.colour)), py::arg("util_gain") = d.util_gain));
    return out;
}

// Python's pre- and post-step functions as a hook of the trial. An exception a
// function raises is kept (the first of a step), the trial's step runs to its
// end without calling Python again, and the caller raises it then: a step is
// never left half done, so the trial goes on as if the hook had returned.
class PythonHook final : public TrialHook {
public:
    PythonHook(py::object pre, py::object post, std::exception_ptr& error) : pre_(std::move(pre)), post_(std::move(post)), error_(error) {}
    void pre_step(Trial& trial) override {
        if (pre_.is_none() || error_) return;
        try {
            pre_(trial.step_index());
        } catch (const py::error_already_set&) {
            error_ = std::current_exception();
        }
    }
    void post_step(Trial&, const StepEvents& e) override {
        if (post_.is_none() || error_) return;
        try {
            call_post(e);
        } catch (const py::error_already_set&) {
            error_ = std::current_exception();
        }
    }

private:
    void call_post(const StepEvents& e) {
        py::list deposits = deposit_dicts(e.deposits);
        py::list grasps;
        for (const GraspEvent& g : e.grasps) grasps.append(py::dict(py::arg("robot") = g.robot, py::arg("puck") = g.puck));
        py::list detaches;
        for (const DetachEvent& d : e.detaches) detaches.append(py::dict(py::arg("robot") = d.robot, py::arg("reason") = d.reason));
        py::list events;
        for (const AppliedEvent& a : e.world_events)
            events.append(py::dict(py::arg("kind") = std::string(name_of(a.event.kind)), py::arg("applied") = a.applied,
                                   py::arg("outcome") = a.outcome, py::arg("robot") = a.robot));
        post_(e.step, py::dict(py::arg("deposits") = deposits, py::arg("grasps") = grasps, py::arg("detaches") = detaches,
                               py::arg("world_events") = events));
    }

    py::object pre_, post_;
    std::exception_ptr& error_;  // the trial's: one slot for all its hooks
};

// One trial, in process. Robots with the algorithm's C++ controller decide
// for themselves; driven robots take the commands Python sets.
class EngineTrial {
public:
    EngineTrial(const World& world, std::uint64_t seed, const std::string& algorithm, const client::ControllerParams& params, int threads)
        : world_(world.def), algorithm_(algorithm), world_path_(world.spec.world) {
        if (!algorithm.empty()) {
            const std::vector<std::string> names = client::algorithm_names();
            if (std::find(names.begin(), names.end(), algorithm) == names.end())
                throw py::value_error("unknown algorithm '" + algorithm + "' (one of " + client::algorithm_names_text() + ", or \"\" for none)");
        }
        if (threads < 0) throw py::value_error("threads must be 1 or more, or 0 for the machine's cores");
        trial_ = std::make_unique<InProcessTrial>(*world_, algorithm, seed, params);
        trial_->trial().sim().set_threads(threads == 0 ? machine_threads() : threads);
        pid_ = ::getpid();
    }

    int robot_count() const { return trial_->sim().robot_count(); }
    int index(int robot) const {
        if (robot < 0 || robot >= robot_count())
            throw py::index_error("no robot " + std::to_string(robot) + " (the trial has " + std::to_string(robot_count()) + ")");
        return robot;
    }

    void add_hook(py::object pre, py::object post) {
        may_change();
        if (started_) throw std::logic_error("hooks are added before the first step");
        hooks_.push_back(std::make_unique<PythonHook>(std::move(pre), std::move(post), hook_error_));
        trial_->add_hook(*hooks_.back());
    }
    void drive(int robot) {
        may_change();
        if (started_) throw std::logic_error("robots are driven from Python from the first step or not at all");
        trial_->drive(index(robot));
    }
    bool driven(int robot) const { return view().driven(index(robot)); }
    bool running(int robot) const { return view().running(index(robot)); }
    int restarts(int robot) const { return view().restarts(index(robot)); }
    void end() {
        may_change();
        trial_->trial().end(TrialEnd::Supervisor);
        raise_hook_error();
    }

    py::bytes readings_bytes(int robot) {
        const troupe_lcm::robot_data_t& d = wire(robot);
        const int size = d.getEncodedSize();
        if (static_cast<int>(encoded_.size()) < size) encoded_.resize(static_cast<std::size_t>(size));
        d.encode(encoded_.data(), 0, size);
        return py::bytes(reinterpret_cast<const char*>(encoded_.data()), static_cast<std::size_t>(size));
    }

    bool set_command(int robot, double vx_mps, double va_radps, int gripper, const std::string& behaviour) {
        if (gripper < 0 || gripper > 5) throw py::value_error("gripper action " + std::to_string(gripper) + " is not one of 0..5 (GripperAction)");
        may_change();
        if (!trial_->driven(index(robot))) throw py::value_error("robot " + std::to_string(robot) + " is not driven from Python (drive() it first)");
        started_ = true;
        cmd_.position2d.vx_mps = vx_mps;
        cmd_.position2d.va_radps = va_radps;
        cmd_.gripper.action = static_cast<std::int8_t>(gripper);
        cmd_.behaviour = behaviour;
        const bool clamped = trial_->set_wire_command(robot, cmd_);
        raise_hook_error();
        return clamped;
    }

    // Every driven robot's command from arrays of robot_count(): vx (m/s), va (rad/s), gripper action.
    void set_commands(py::buffer vx, py::buffer va, py::buffer gripper) {
        may_change();
        const py::ssize_t n = robot_count();
        py::buffer_info vi = checked<double>(vx, "vx_mps", {n}, false), wi = checked<double>(va, "va_radps", {n}, false);
        py::buffer_info gi = checked<std::int8_t>(gripper, "gripper", {n}, false);
        const double* v = data<double>(vi);
        const double* w = data<double>(wi);
        const std::int8_t* g = data<std::int8_t>(gi);
        for (int i = 0; i < n; ++i)
            if (g[i] < 0 || g[i] > 5) throw py::value_error("gripper[" + std::to_string(i) + "] = " + std::to_string(g[i]) + " is not one of 0..5");
        started_ = true;
        cmd_.behaviour.clear();
        for (int i = 0; i < n; ++i) {
            if (!trial_->driven(i)) continue;
            cmd_.position2d.vx_mps = v[i];
            cmd_.position2d.va_radps = w[i];
            cmd_.gripper.action = g[i];
            trial_->set_wire_command(i, cmd_);
        }
        raise_hook_error();
    }

    // k steps (fewer when the trial ends); the number taken.
    int step(int k) {
        if (k < 0) throw py::value_error("steps must be 0 or more");
        may_change();
        fork_check();
        started_ = true;
        const std::int64_t before = trial_->trial().step_index();
        if (hooks_.empty()) {
            Stepping guard(*this, true);
            py::gil_scoped_release release;
            step_inside(k);
        } else {
            Stepping guard(*this, false);
            for (int i = 0; i < k && !trial_->trial().finished(); ++i) {
                trial_->step();
                if (hook_error_) break;
            }
        }
        raise_hook_error();
        return static_cast<int>(trial_->trial().step_index() - before);
    }
    // A driven robot's speeds hold from step to step; its gripper action acts once (the Simulation's rule).
    void step_inside(int k) {
        for (int i = 0; i < k && !trial_->trial().finished(); ++i) trial_->step();
    }

    // While a trial steps without the interpreter's lock, another Python thread may not touch it at all;
    // while it steps with the lock (its Python hooks run), nothing may change it, from a hook or a thread.
    void not_stepping() const {
        if (unlocked_.load(std::memory_order_acquire)) throw std::runtime_error("the trial is being stepped by another thread");
    }
    void may_change() const {
        not_stepping();
        if (in_step_) throw std::runtime_error("the trial is in the middle of a step (a hook may read it, not change or step it)");
    }
    // Threads do not survive fork(): a trial sensing on several threads is stepped in the process that made it.
    void fork_check() const {
        if (::getpid() != pid_ && trial_->sim().threads() > 1)
            throw std::runtime_error("this trial senses on " + std::to_string(trial_->sim().threads()) +
                                     " threads, which a forked process does not have: make the trial in the process that steps it");
    }
    struct Stepping {
        Stepping(EngineTrial& t, bool unlocked) : trial(t), unlocked_(unlocked) {
            if (unlocked_) trial.unlocked_.store(true, std::memory_order_release);
            else trial.in_step_ = true;
        }
        ~Stepping() {
            if (unlocked_) trial.unlocked_.store(false, std::memory_order_release);
            else trial.in_step_ = false;
        }
        Stepping(const Stepping&) = delete;
        Stepping& operator=(const Stepping&) = delete;
        EngineTrial& trial;
        bool unlocked_;
    };

    // Arrays the caller owns, robot by robot in index order (the wire's values).
    void fill_laser(py::buffer out) {
        const py::ssize_t n = robot_count(), beams = laser_beams();
        py::buffer_info view = checked<float>(out, "laser", {n, beams}, true);
        float* p = data<float>(view);
        for (int i = 0; i < n; ++i) {
            const troupe_lcm::laser_data_t& l = wire(i).laser;
            const int count = std::min<int>(l.count, static_cast<int>(beams));
            std::memcpy(p + i * beams, l.ranges_m.data(), static_cast<std::size_t>(count) * sizeof(float));
            std::fill(p + i * beams + count, p + (i + 1) * beams, l.max_range_m);
        }
    }
    // Per robot, its nearest `blobs` blobs: present (1/0), red, green, blue (0..1), range (m), bearing (rad).
    void fill_blobs(py::buffer out, int blobs) {
        const py::ssize_t n = robot_count();
        if (blobs < 0) throw py::value_error("blobs must be 0 or more");
        py::buffer_info view = checked<float>(out, "blobs", {n, blobs, 6}, true);
        float* p = data<float>(view);
        std::fill(p, p + n * blobs * 6, 0.0F);
        for (int i = 0; i < n; ++i) {
            const troupe_lcm::blobfinder_data_t& b = wire(i).blobfinder;
            for (int k = 0; k < std::min(blobs, b.blobs_count); ++k) {
                const troupe_lcm::blobfinder_blob_t& x = b.blobs[static_cast<std::size_t>(k)];
                float* row = p + (i * blobs + k) * 6;
                row[0] = 1.0F;
                row[1] = static_cast<float>((x.color >> 16) & 0xFF) / 255.0F;
                row[2] = static_cast<float>((x.color >> 8) & 0xFF) / 255.0F;
                row[3] = static_cast<float>(x.color & 0xFF) / 255.0F;
                row[4] = x.range_m;
                row[5] = x.bearing_rad;
            }
        }
    }
    void fill_gps(py::buffer out) {
        const py::ssize_t n = robot_count();
        py::buffer_info view = checked<double>(out, "gps", {n, 3}, true);
        double* p = data<double>(view);
        for (int i = 0; i < n; ++i) {
            const troupe_lcm::gps_data_t& g = wire(i).gps;
            p[i * 3] = g.x_m, p[i * 3 + 1] = g.y_m, p[i * 3 + 2] = g.heading_rad;
        }
    }
    // px, py, pa, vx, vy, va, stall (1/0).
    void fill_position2d(py::buffer out) {
        const py::ssize_t n = robot_count();
        py::buffer_info view = checked<double>(out, "position2d", {n, 7}, true);
        double* p = data<double>(view);
        for (int i = 0; i < n; ++i) {
            const troupe_lcm::position2d_data_t& q = wire(i).position2d;
            double* row = p + i * 7;
            row[0] = q.px_m, row[1] = q.py_m, row[2] = q.pa_rad, row[3] = q.vx_mps, row[4] = q.vy_mps, row[5] = q.va_radps;
            row[6] = q.stall ? 1.0 : 0.0;
        }
    }
    // paddles, lift (the wire's gripper_data_t states), beams, stored.
    void fill_gripper(py::buffer out) {
        const py::ssize_t n = robot_count();
        py::buffer_info view = checked<std::int32_t>(out, "gripper", {n, 4}, true);
        std::int32_t* p = data<std::int32_t>(view);
        for (int i = 0; i < n; ++i) {
            const troupe_lcm::gripper_data_t& g = wire(i).gripper;
            p[i * 4] = g.paddles, p[i * 4 + 1] = g.lift, p[i * 4 + 2] = g.beams, p[i * 4 + 3] = g.stored;
        }
    }

    int laser_beams() const {
        not_stepping();
        int most = 0;
        for (int i = 0; i < robot_count(); ++i) most = std::max(most, static_cast<int>(trial_->sim().readings(i).laser.ranges_m.size()));
        return most;
    }

    std::string results_json() const {
        not_stepping();
        TrialInfo info;
        info.world_file = world_path_;
        info.world_hash = world_file_hash(world_path_);
        info.mode = "inprocess";
        return troupe::results_json(trial_->trial(), info);
    }

    // The trial, to read (the bindings' properties): refused while another thread steps it.
    const InProcessTrial& view() const {
        not_stepping();
        return *trial_;
    }
    InProcessTrial& inner() { return *trial_; }
    bool has_hooks() const { return !hooks_.empty(); }
    void mark_started() { started_ = true; }

private:
    // The readings of the current step; the first call starts the trial (its step-0 hooks run).
    const troupe_lcm::robot_data_t& wire(int robot) {
        not_stepping();
        if (!started_ && !in_step_) {
            started_ = true;
            const troupe_lcm::robot_data_t& d = trial_->wire_readings(index(robot));
            raise_hook_error();
            return d;
        }
        return trial_->wire_readings(index(robot));
    }
    void raise_hook_error() {
        if (!hook_error_) return;
        std::exception_ptr e = std::exchange(hook_error_, nullptr);
        std::rethrow_exception(e);
    }

    std::shared_ptr<const WorldDef> world_;  // outlives the trial, which refers to it
    std::string algorithm_;
    std::string world_path_;  // as results.json names it
    std::unique_ptr<InProcessTrial> trial_;
    std::vector<std::unique_ptr<PythonHook>> hooks_;
    troupe_lcm::robot_cmd_t cmd_{};
    std::vector<std::uint8_t> encoded_;
    bool started_ = false;
    std::atomic<bool> unlocked_{false};  // stepping without the interpreter's lock
    bool in_step_ = false;               // stepping with it (Python hooks run)
    std::exception_ptr hook_error_;      // what a hook raised during the step under way
    ::pid_t pid_ = 0;                    // the process that made the trial
};

// The trial drawn as troupe-view draws it (tools/inprocess/trial_picture.hpp), for render_mode="rgb_array".
class Picture {
public:
    Picture(EngineTrial& trial, int trail_frames) : trial_(trial) {
        try {
            picture_ = std::make_unique<TrialPicture>(trial.inner().trial(), trail_frames);
        } catch (const std::invalid_argument& e) {
            throw py::value_error(e.what());
        }
    }
    // (RGB8 bytes, row-major from the top row, height, width).
    py::tuple rgb(int width_px) {
        trial_.not_stepping();
        view::RgbFrame frame;
        try {
            frame = picture_->rgb(width_px);
        } catch (const std::invalid_argument& e) {
            throw py::value_error(e.what());
        }
        return py::make_tuple(py::bytes(reinterpret_cast<const char*>(frame.rgb.data()), frame.rgb.size()), frame.height_px,
                              frame.width_px);
    }

private:
    EngineTrial& trial_;
    std::unique_ptr<TrialPicture> picture_;
};

// Steps each trial of a batch k steps, the trials shared out over a pool of threads
// (each trial is stepped by one thread at a time, so each ends as it would alone).
// The batch holds its trials (Python references) while the lock is released.
void step_batch(const py::sequence& items, int k, int threads) {
    if (k < 0) throw py::value_error("steps must be 0 or more");
    std::vector<py::object> held;
    std::vector<EngineTrial*> trials;
    for (const py::handle item : items) {
        if (item.is_none()) throw py::value_error("a batch holds trials, not None");
        held.push_back(py::reinterpret_borrow<py::object>(item));
        trials.push_back(held.back().cast<EngineTrial*>());
    }
    std::vector<const EngineTrial*> sorted(trials.begin(), trials.end());
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) throw py::value_error("a batch holds the same trial twice");
    for (EngineTrial* t : trials) {
        if (t->has_hooks()) throw py::value_error("a trial with Python hooks cannot be stepped in a batch (step it alone)");
        t->may_change();
        t->fork_check();
    }
    for (EngineTrial* t : trials) t->mark_started();
    std::vector<std::unique_ptr<EngineTrial::Stepping>> guards;
    for (EngineTrial* t : trials) guards.push_back(std::make_unique<EngineTrial::Stepping>(*t, true));
    const int want = threads == 0 ? machine_threads() : std::max(1, threads);
    // One pool per calling thread; one made before a fork() has no threads in the child: it is left (not joined) and made anew.
    static thread_local std::unique_ptr<WorkerPool> pool;
    static thread_local ::pid_t pool_pid = 0;
    if (pool && pool_pid != ::getpid()) (void)pool.release();
    if (!pool || pool->threads() != want) {
        pool = std::make_unique<WorkerPool>(want);
        pool_pid = ::getpid();
    }
    py::gil_scoped_release release;
    pool->parallel_for(static_cast<int>(trials.size()), 1, [&](int begin, int end) {
        for (int i = begin; i < end; ++i) trials[static_cast<std::size_t>(i)]->step_inside(k);
    });
}

}  // namespace
}  // namespace troupe::python

PYBIND11_MODULE(troupe_engine, mod) {
    using namespace troupe;
    using namespace troupe::python;
    mod.doc() = "troupe's in-process trial library (client/python/troupe/engine.py wraps it; docs/PYTHON.md)";

    py::class_<run::TrialSpec>(mod, "TrialSpec", "One trial of an experiment file, as troupe-run expands it")
        .def_readonly("index", &run::TrialSpec::index)
        .def_readonly("world", &run::TrialSpec::world)
        .def_readonly("world_name", &run::TrialSpec::world_name)
        .def_readonly("algorithm", &run::TrialSpec::algorithm)
        .def_readonly("params", &run::TrialSpec::params)
        .def_readonly("trial", &run::TrialSpec::trial)
        .def_readonly("seed", &run::TrialSpec::seed)
        .def_readonly("robots", &run::TrialSpec::robots)
        .def_readonly("time_limit_s", &run::TrialSpec::time_limit_s)
        .def_readonly("condition", &run::TrialSpec::condition)
        .def_readonly("events_yaml", &run::TrialSpec::events_yaml)
        .def_readonly("reading", &run::TrialSpec::reading)
        .def_readonly("layout", &run::TrialSpec::layout)
        .def_readonly("key", &run::TrialSpec::key)
        .def_property_readonly("settings", [](const run::TrialSpec& s) {
            std::vector<std::pair<std::string, double>> out;
            for (const run::Setting& x : s.settings) out.emplace_back(x.key, x.value);
            return out;
        })
        .def_property_readonly("cell", &run::TrialSpec::cell);

    mod.def("experiment_trials", [](const std::string& path) {
        try {
            return run::expand(run::load_experiment_file(path), "python");
        } catch (const std::exception& e) {
            throw py::value_error(path + ": " + e.what());
        }
    }, py::arg("path"), "Every trial of an experiment file, in troupe-run's order, with its seed");

    py::class_<World>(mod, "World", "A world as a trial runs it")
        .def_property_readonly("name", [](const World& w) { return w.def->name; })
        .def_property_readonly("path", [](const World& w) { return w.spec.world; })
        .def_property_readonly("robot_names", [](const World& w) { return w.robot_names; })
        .def_property_readonly("time_step_s", [](const World& w) { return w.def->time_step_s; })
        .def_property_readonly("time_limit_s", [](const World& w) { return w.def->time_limit_s; })
        .def_property_readonly("arena_m", [](const World& w) { return std::pair(w.def->arena.width_m, w.def->arena.height_m); })
        .def_property_readonly("home", [](const World& w) {
            return std::tuple(w.def->home.x_min_m, w.def->home.x_max_m, w.def->home.y_min_m, w.def->home.y_max_m);
        })
        .def_property_readonly("extra_homes", [](const World& w) {
            std::vector<std::tuple<double, double, double, double>> out;
            for (const RectDef& h : w.def->homes) out.emplace_back(h.x_min_m, h.x_max_m, h.y_min_m, h.y_max_m);
            return out;
        })
        .def_property_readonly("puck_count", [](const World& w) { return static_cast<int>(w.def->pucks.size()); });

    mod.def("load_world", [](const std::string& path, int robots, double time_limit_s, const std::vector<std::pair<std::string, double>>& settings,
                           const std::string& events_yaml, std::int64_t layout) {
        return load_world(spec_of(path, robots, time_limit_s, settings, events_yaml, layout));
    }, py::arg("path"), py::arg("robots") = 0, py::arg("time_limit_s") = 0.0,
       py::arg("settings") = std::vector<std::pair<std::string, double>>{}, py::arg("events_yaml") = "", py::arg("layout") = run::kOwnLayout);
    mod.def("load_world_of", [](const run::TrialSpec& spec) { return load_world(spec); }, py::arg("spec"));

    py::class_<Picture>(mod, "Picture", "A trial drawn as troupe-view render draws it")
        .def("rgb", &Picture::rgb, py::arg("width_px") = 400, "(RGB8 bytes, height, width) of the trial as it is now");

    py::class_<EngineTrial>(mod, "Trial", "One trial in process")
        .def(py::init([](const World& w, std::uint64_t seed, const std::string& algorithm, const std::string& params_file, int threads) {
                 // The parameter file with the world's reading keys that are controller keys set, as troupe-run sets them.
                 run::TrialSpec spec = w.spec;
                 spec.params = params_file;
                 client::ControllerParams params;
                 try {
                     params = run::params_of(spec);
                 } catch (const std::exception& e) {
                     throw py::value_error((params_file.empty() ? std::string("the controller parameters") : params_file) + ": " + e.what());
                 }
                 return std::make_unique<EngineTrial>(w, seed, algorithm, params, threads);
             }),
             py::arg("world"), py::arg("seed"), py::arg("algorithm") = "", py::arg("params") = "", py::arg("threads") = 1)
        .def_static("of_spec", [](const run::TrialSpec& spec, const World& w, int threads) {
                 client::ControllerParams params;
                 try {
                     params = run::params_of(spec);  // the parameter file with the reading's parameter keys set
                 } catch (const std::exception& e) {
                     throw py::value_error(spec.params + ": " + e.what());
                 }
                 return std::make_unique<EngineTrial>(w, spec.seed, spec.algorithm, params, threads);
             }, py::arg("spec"), py::arg("world"), py::arg("threads") = 1,
             "The trial of an experiment: its world (load_world_of(spec)), seed, algorithm and parameters with the reading's keys")
        .def_property_readonly("robot_count", &EngineTrial::robot_count)
        .def_property_readonly("robot_names", [](const EngineTrial& t) {
            std::vector<std::string> out;
            for (const RobotDef& r : t.view().trial().world().robots) out.push_back(r.name);  // with any that joined
            return out;
        })
        .def("robot_index", [](const EngineTrial& t, const std::string& name) {
            const int i = t.view().sim().robot_index(name);
            if (i < 0) throw py::key_error("no robot named '" + name + "' in the trial");
            return i;
        })
        .def("drive", &EngineTrial::drive, py::arg("robot"))
        .def("driven", &EngineTrial::driven, py::arg("robot"))
        .def("running", &EngineTrial::running, py::arg("robot"), "False while a world event's kill has stopped the robot's process")
        .def("restarts", &EngineTrial::restarts, py::arg("robot"), "How many times the robot's process has started afresh (a recover, a join)")
        .def("add_hook", &EngineTrial::add_hook, py::arg("pre_step") = py::none(), py::arg("post_step") = py::none())
        .def("readings_bytes", &EngineTrial::readings_bytes, py::arg("robot"))
        .def("set_command", &EngineTrial::set_command, py::arg("robot"), py::arg("vx_mps"), py::arg("va_radps"), py::arg("gripper") = 0,
             py::arg("behaviour") = "")
        .def("set_commands", &EngineTrial::set_commands, py::arg("vx_mps"), py::arg("va_radps"), py::arg("gripper"))
        .def("step", &EngineTrial::step, py::arg("steps") = 1)
        .def("end", &EngineTrial::end)
        .def("fill_laser", &EngineTrial::fill_laser, py::arg("out"))
        .def("fill_blobs", &EngineTrial::fill_blobs, py::arg("out"), py::arg("blobs"))
        .def("fill_gps", &EngineTrial::fill_gps, py::arg("out"))
        .def("fill_position2d", &EngineTrial::fill_position2d, py::arg("out"))
        .def("fill_gripper", &EngineTrial::fill_gripper, py::arg("out"))
        .def_property_readonly("laser_beams", &EngineTrial::laser_beams)
        .def_property_readonly("step_index", [](const EngineTrial& t) { return t.view().trial().step_index(); })
        .def_property_readonly("sim_time_s", [](const EngineTrial& t) { return t.view().sim().sim_time_s(); })
        .def_property_readonly("finished", [](const EngineTrial& t) { return t.view().trial().finished(); })
        .def_property_readonly("end_reason", [](const EngineTrial& t) { return std::string(name_of(t.view().trial().end_reason())); })
        .def_property_readonly("status", [](const EngineTrial& t) { return std::string(status_of(t.view().trial().end_reason())); })
        .def_property_readonly("util", [](const EngineTrial& t) { return t.view().sim().metric().util(); })
        .def_property_readonly("util_final", [](const EngineTrial& t) { return t.view().sim().metric().util_final(); })
        .def_property_readonly("pucks_home", [](const EngineTrial& t) {
            const SequentialUtility& m = t.view().sim().metric();
            return py::dict(py::arg("red") = m.home(Colour::Red), py::arg("green") = m.home(Colour::Green), py::arg("blue") = m.home(Colour::Blue));
        })
        .def_property_readonly("pucks_total", [](const EngineTrial& t) {
            const SequentialUtility& m = t.view().sim().metric();
            return py::dict(py::arg("red") = m.total(Colour::Red), py::arg("green") = m.total(Colour::Green), py::arg("blue") = m.total(Colour::Blue));
        })
        .def_property_readonly("state_hash", [](const EngineTrial& t) { return t.view().sim().state_hash(); })
        .def_property_readonly("deposits", [](const EngineTrial& t) { return deposit_dicts(t.view().sim().deposits()); })
        .def("deposits_since", [](const EngineTrial& t, std::size_t first) {
            const std::vector<Deposit>& all = t.view().sim().deposits();
            return deposit_dicts(std::span<const Deposit>(all).subspan(std::min(first, all.size())));
        }, py::arg("first"), "The deposits from the first-th on (0: all), in step order")
        .def_property_readonly("deposit_count", [](const EngineTrial& t) { return t.view().sim().deposits().size(); })
        .def("behaviour", [](const EngineTrial& t, int robot) { return t.view().trial().behaviour(t.index(robot)); }, py::arg("robot"))
        .def("robot_pose", [](const EngineTrial& t, int robot) {
            const Pose2 p = t.view().sim().robot_pose(t.index(robot));
            return std::tuple(p.x_m, p.y_m, p.yaw_rad);
        }, py::arg("robot"))
        .def("robot_limits", [](const EngineTrial& t, int robot) {
            const RobotBodyDef& b = t.view().sim().robot_model(t.index(robot)).body;
            return std::pair(b.max_speed_mps, deg_to_rad(b.max_turn_rate_dps));
        }, py::arg("robot"), "(forward speed limit m/s, turn-rate limit rad/s) of the robot's model")
        .def("results_json", &EngineTrial::results_json)
        .def("picture", [](EngineTrial& t, int trail_frames) { return std::make_unique<Picture>(t, trail_frames); },
             py::arg("trail_frames") = TrialPicture::kDefaultTrailFrames, py::keep_alive<0, 1>(),
             "A picture of the trial: each rgb() draws it as it is then (trails reach trail_frames frames back)");

    mod.def("step_batch", &step_batch, py::arg("trials"), py::arg("steps") = 1, py::arg("threads") = 0,
          "Steps every trial of the list, on a pool of threads (0: the machine's cores)");
}
