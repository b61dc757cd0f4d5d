#include "resim_recording.hpp"

#include "channels.hpp"
#include "hash.hpp"
#include "lcm_codec.hpp"
#include "results_writer.hpp"
#include "stage_world.hpp"
#include "strict_yaml.hpp"
#include "varint.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace troupe {

namespace {

void put_le(std::vector<std::uint8_t>& out, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void put_double(std::vector<std::uint8_t>& out, double d) {
    std::uint64_t v = 0;
    std::memcpy(&v, &d, sizeof v);
    put_le(out, v);
}

void put_text(std::vector<std::uint8_t>& out, std::string_view s) {
    put_varint(out, s.size());
    out.insert(out.end(), s.begin(), s.end());
}

enum Kind : std::uint8_t { kCommand = 1, kDetach = 2, kScheduled = 3, kEnded = 4, kHash = 5, kMoved = 6 };

// Reads the byte form back, for describe() and ended_with(); false at the end or at bytes it does not know.
struct InputReader {
    const std::vector<std::uint8_t>& b;
    std::size_t at = 0;

    bool varint(std::uint64_t& v) {
        v = 0;
        for (int shift = 0; shift < 64 && at < b.size(); shift += 7) {
            const std::uint8_t byte = b[at++];
            v |= static_cast<std::uint64_t>(byte & 0x7F) << shift;
            if ((byte & 0x80) == 0) return true;
        }
        return false;
    }
    bool le(std::uint64_t& v) {
        if (b.size() - at < 8) return false;
        v = 0;
        for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(b[at + static_cast<std::size_t>(i)]) << (8 * i);
        at += 8;
        return true;
    }
    bool real(double& d) {
        std::uint64_t v = 0;
        if (!le(v)) return false;
        std::memcpy(&d, &v, sizeof d);
        return true;
    }
    bool text(std::string& s) {
        std::uint64_t n = 0;
        if (!varint(n) || n > b.size() - at) return false;
        s.assign(reinterpret_cast<const char*>(b.data() + at), static_cast<std::size_t>(n));
        at += static_cast<std::size_t>(n);
        return true;
    }
    bool byte(std::uint8_t& v) {
        if (at >= b.size()) return false;
        v = b[at++];
        return true;
    }
};

// One input as read back: kind, and the fields of that kind.
struct Input {
    std::uint8_t kind = 0;
    std::uint64_t robot = 0;   // command, detach
    RobotCommand command;      // command (gripper: the wire's byte, checked by who uses it)
    std::uint8_t gripper = 0;  // command
    std::string text;          // command: behaviour; detach: reason; scheduled: kind; moved: the object
    Pose2 pose;                // moved
    std::uint8_t end = 0;      // ended: the TrialEnd byte
    std::uint64_t hash = 0;    // hash
};

enum class Read { Input, End, Unknown };

// The input at r's position, r moved past it; Unknown for a kind or fields this build does not know.
Read read_input(InputReader& r, Input& in) {
    if (!r.byte(in.kind)) return Read::End;
    bool ok = false;
    switch (in.kind) {
        case kCommand:
            ok = r.varint(in.robot) && r.real(in.command.forward_mps) && r.real(in.command.turn_radps) && r.byte(in.gripper) && r.text(in.text);
            break;
        case kDetach: ok = r.varint(in.robot) && r.text(in.text); break;
        case kScheduled: ok = r.text(in.text); break;
        case kMoved: ok = r.text(in.text) && r.real(in.pose.x_m) && r.real(in.pose.y_m) && r.real(in.pose.yaw_rad); break;
        case kEnded: ok = r.byte(in.end); break;
        case kHash: ok = r.le(in.hash); break;
        default: break;
    }
    return ok ? Read::Input : Read::Unknown;
}

// An integer of the header within [lo, hi] (hi >= 0): nlohmann's get<int> of a number out of range
// would be undefined behaviour.
std::int64_t integer_field(const nlohmann::json& j, const char* key, std::int64_t lo, std::int64_t hi, const std::string& where) {
    const nlohmann::json& v = j.at(key);
    if (v.is_number_unsigned()) {
        const auto u = v.get<std::uint64_t>();
        if (u <= static_cast<std::uint64_t>(hi) && static_cast<std::int64_t>(u) >= lo) return static_cast<std::int64_t>(u);
    } else if (v.is_number_integer()) {
        const auto i = v.get<std::int64_t>();
        if (i >= lo && i <= hi) return i;
    }
    throw resim::ReplayError(where + ": the re-simulation header's " + key + " is not an integer from " + std::to_string(lo) + " to " +
                             std::to_string(hi));
}

}  // namespace

std::string resim_build_name() {
#ifdef TROUPE_VERSION
    const std::string version = TROUPE_VERSION;
#else
    const std::string version = "unknown";
#endif
    return "troupe " + version + ", " + std::string(__VERSION__);
}

ResimHeader ResimHeader::of_trial(const WorldDef& world, const std::string& world_file, std::uint64_t seed, const std::string& algorithm,
                                  const std::string& params_file) {
    ResimHeader h;
    h.build = resim_build_name();
    h.world_file = world_file;
    if (!is_stage_world_path(world_file)) h.world_text = read_config_file<std::runtime_error>(world_file, "world file");
    h.world_hash = world_file_hash(world_file);
    h.time_limit_s = world.time_limit_s;
    h.world_digest = digest_of(world);
    h.seed = seed;
    h.algorithm = algorithm;
    if (!params_file.empty()) {
        h.params_name = params_file;
        h.params_text = read_config_file<std::runtime_error>(params_file, "parameter file");
    }
    h.robots = static_cast<int>(world.robots.size());
    return h;
}

std::string ResimHeader::digest_of(const WorldDef& world) {
    troupe_lcm::world_geometry_t g{};
    encode_geometry(world, g);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(g.getEncodedSize()));
    g.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    return hex16(fnv1a64_bytes(bytes.data(), bytes.size()));
}

std::string ResimHeader::to_json() const {
    const nlohmann::json j = {{"format", "troupe-resim/1"},
                              {"build", build},
                              {"channel_prefix", channel_prefix},
                              {"trial_id", trial_id},
                              {"world_file", world_file},
                              {"world_text", world_text},
                              {"world_hash", world_hash},
                              {"time_limit_s", time_limit_s},
                              {"world_digest", world_digest},
                              {"seed", seed},
                              {"algorithm", algorithm},
                              {"params_name", params_name},
                              {"params_text", params_text},
                              {"horizons_s", options.horizons_s},
                              {"stall_flag_s", options.stall_flag_s},
                              {"status_every", feed.status_every},
                              {"snapshot_every", feed.snapshot_every},
                              {"robots", robots}};
    return j.dump();
}

ResimHeader ResimHeader::from_json(const std::vector<std::uint8_t>& bytes, const std::string& where) {
    ResimHeader h;
    try {
        const nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end());
        if (j.at("format") != "troupe-resim/1")
            throw resim::ReplayError(where + ": a re-simulation recording of format " + j.at("format").dump() + ", which this build does not read");
        h.build = j.at("build").get<std::string>();
        h.channel_prefix = j.at("channel_prefix").get<std::string>();
        h.trial_id = integer_field(j, "trial_id", std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max(), where);
        h.world_file = j.at("world_file").get<std::string>();
        h.world_text = j.at("world_text").get<std::string>();
        h.world_hash = j.at("world_hash").get<std::string>();
        h.world_digest = j.at("world_digest").get<std::string>();
        // Simulated seconds, within the world key's own range (docs/WORLDS.md): a step count is made of them.
        auto seconds = [&](double v, const std::string& key, bool zero_allowed) {
            if (!(std::isfinite(v) && ((zero_allowed && v == 0) || (v >= 0.1 && v <= 1e7))))
                throw resim::ReplayError(where + ": the re-simulation header's " + key + " is not " + (zero_allowed ? "0 or " : "") +
                                         "a number of seconds from 0.1 to 1e7");
            return v;
        };
        h.time_limit_s = seconds(j.at("time_limit_s").get<double>(), "time_limit_s", true);
        const nlohmann::json& seed = j.at("seed");
        if (!seed.is_number_unsigned()) throw resim::ReplayError(where + ": the re-simulation header's seed is not an unsigned 64-bit integer");
        h.seed = seed.get<std::uint64_t>();
        h.algorithm = j.at("algorithm").get<std::string>();
        h.params_name = j.at("params_name").get<std::string>();
        h.params_text = j.at("params_text").get<std::string>();
        h.options.horizons_s = j.at("horizons_s").get<std::vector<double>>();
        if (h.options.horizons_s.size() > 64) throw resim::ReplayError(where + ": the re-simulation header has more than 64 horizons_s");
        for (double v : h.options.horizons_s) seconds(v, "horizons_s", false);
        h.options.stall_flag_s = seconds(j.at("stall_flag_s").get<double>(), "stall_flag_s", false);
        h.feed.status_every = static_cast<int>(integer_field(j, "status_every", 0, 1 << 30, where));
        h.feed.snapshot_every = static_cast<int>(integer_field(j, "snapshot_every", 0, 1 << 30, where));
        h.robots = static_cast<int>(integer_field(j, "robots", 0, 1 << 20, where));
    } catch (const nlohmann::json::exception& e) {
        throw resim::ReplayError(where + ": the re-simulation header is damaged (" + e.what() + ")");
    }
    return h;
}

void InputBytes::command(std::vector<std::uint8_t>& out, int robot, const RobotCommand& c, std::string_view behaviour) {
    out.push_back(kCommand);
    put_varint(out, static_cast<std::uint64_t>(robot));
    put_double(out, c.forward_mps);
    put_double(out, c.turn_radps);
    out.push_back(static_cast<std::uint8_t>(c.gripper));
    put_text(out, behaviour);
}

void InputBytes::detach(std::vector<std::uint8_t>& out, int robot, std::string_view reason) {
    out.push_back(kDetach);
    put_varint(out, static_cast<std::uint64_t>(robot));
    put_text(out, reason);
}

void InputBytes::scheduled(std::vector<std::uint8_t>& out, std::string_view kind) {
    out.push_back(kScheduled);
    put_text(out, kind);
}

void InputBytes::moved(std::vector<std::uint8_t>& out, std::string_view object, const Pose2& pose) {
    out.push_back(kMoved);
    put_text(out, object);
    put_double(out, pose.x_m);
    put_double(out, pose.y_m);
    put_double(out, pose.yaw_rad);
}

void InputBytes::ended(std::vector<std::uint8_t>& out, TrialEnd reason) {
    out.push_back(kEnded);
    out.push_back(static_cast<std::uint8_t>(reason));
}

void InputBytes::hash(std::vector<std::uint8_t>& out, std::uint64_t state_hash) {
    out.push_back(kHash);
    put_le(out, state_hash);
}

namespace {

// The input at r's position, said in words; r moves past it. false at the end.
bool describe_one(InputReader& r, std::string& out) {
    Input in;
    const Read read = read_input(r, in);
    if (read == Read::End) return false;
    if (read == Read::Unknown) {
        out = "bytes this build does not know";
        r.at = r.b.size();
        return true;
    }
    std::ostringstream text;
    text.precision(17);
    switch (in.kind) {
        case kCommand:
            text << "robot " << in.robot << " command forward " << in.command.forward_mps << " m/s, turn " << in.command.turn_radps
                 << " rad/s, gripper " << int{in.gripper} << ", " << (in.text.empty() ? "no behaviour" : in.text);
            break;
        case kDetach: text << "robot " << in.robot << " detached (" << in.text << ")"; break;
        case kScheduled: text << "a " << in.text << " world event from outside"; break;
        case kMoved:
            text << in.text << " moved from outside to x " << in.pose.x_m << " m, y " << in.pose.y_m << " m, yaw " << in.pose.yaw_rad << " rad";
            break;
        case kEnded: text << "ended (" << name_of(static_cast<TrialEnd>(in.end)) << ")"; break;
        default: text << "state hash " << std::hex << in.hash; break;
    }
    out = text.str();
    return true;
}

}  // namespace

std::pair<std::string, std::string> InputBytes::first_difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
    InputReader ra{a}, rb{b};
    while (true) {
        const std::size_t from_a = ra.at, from_b = rb.at;
        std::string da = "no input", db = "no input";
        const bool more_a = describe_one(ra, da), more_b = describe_one(rb, db);
        if (!more_a && !more_b) return {da, db};
        const bool same = more_a && more_b && ra.at - from_a == rb.at - from_b &&
                          std::equal(a.begin() + static_cast<std::ptrdiff_t>(from_a), a.begin() + static_cast<std::ptrdiff_t>(ra.at),
                                     b.begin() + static_cast<std::ptrdiff_t>(from_b));
        if (!same) return {da, db};
    }
}

std::string InputBytes::first_from_outside(const std::vector<std::uint8_t>& bytes) {
    InputReader r{bytes};
    while (true) {
        InputReader at = r;
        Input in;
        if (read_input(r, in) != Read::Input) return "";
        if (in.kind != kScheduled && in.kind != kMoved) continue;
        std::string said;
        describe_one(at, said);
        return said;
    }
}

bool InputBytes::ended_with(const std::vector<std::uint8_t>& bytes, TrialEnd& reason) {
    InputReader r{bytes};
    Input in;
    while (read_input(r, in) == Read::Input)
        if (in.kind == kEnded && in.end <= static_cast<std::uint8_t>(TrialEnd::NoRobots)) {
            reason = static_cast<TrialEnd>(in.end);
            return true;
        }
    return false;
}

bool InputBytes::give_until_end(const std::vector<std::uint8_t>& bytes, Trial& trial, TrialEnd& reason) {
    InputReader r{bytes};
    Input in;
    while (read_input(r, in) == Read::Input) {
        const bool robot_known = in.robot < static_cast<std::uint64_t>(trial.sim().robot_count());
        if (in.kind == kCommand) {
            if (!robot_known || in.gripper > static_cast<std::uint8_t>(GripperAction::Stop)) return false;
            in.command.gripper = static_cast<GripperAction>(in.gripper);
            trial.set_command(static_cast<int>(in.robot), in.command, in.text);
        } else if (in.kind == kDetach) {
            if (!robot_known) return false;
            trial.note_detach(static_cast<int>(in.robot), in.text);
        } else if (in.kind == kEnded) {
            if (in.end > static_cast<std::uint8_t>(TrialEnd::NoRobots)) return false;
            reason = static_cast<TrialEnd>(in.end);
            return true;
        }
    }
    return false;
}

void InputJournal::watch(Trial& trial) {
    trial.observe_inputs(*this);
    trial.add_hook(*this);
}

void InputJournal::noted(int robot, std::size_t from) {
    if (!entries_.empty() && entries_.back().robot > robot) in_order_ = false;
    entries_.push_back({robot, from, pending_.size()});
}

void InputJournal::command(int robot, const RobotCommand& c, std::string_view behaviour) {
    const std::size_t from = pending_.size();
    InputBytes::command(pending_, robot, c, behaviour);
    noted(robot, from);
}

void InputJournal::detach(int robot, std::string_view reason) {
    const std::size_t from = pending_.size();
    InputBytes::detach(pending_, robot, reason);
    noted(robot, from);
}

void InputJournal::scheduled(const WorldEvent& event) {
    const std::size_t from = pending_.size();
    InputBytes::scheduled(pending_, name_of(event.kind));
    noted(std::numeric_limits<int>::max(), from);
}

void InputJournal::moved(std::string_view object, const Pose2& pose) {
    const std::size_t from = pending_.size();
    InputBytes::moved(pending_, object, pose);
    noted(std::numeric_limits<int>::max(), from);
}

void InputJournal::ended(TrialEnd reason) {
    const std::size_t from = pending_.size();
    InputBytes::ended(pending_, reason);
    noted(std::numeric_limits<int>::max(), from);
}

const std::vector<std::uint8_t>& InputJournal::take(const Trial* hash_of) {
    std::vector<std::uint8_t>* out = &pending_;
    if (!in_order_) {
        std::stable_sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.robot < b.robot; });
        ordered_.clear();
        for (const Entry& e : entries_)
            ordered_.insert(ordered_.end(), pending_.begin() + static_cast<std::ptrdiff_t>(e.from), pending_.begin() + static_cast<std::ptrdiff_t>(e.to));
        pending_.swap(ordered_);
    }
    if (hash_of != nullptr) InputBytes::hash(*out, hash_of->sim().state_hash());
    entries_.clear();
    in_order_ = true;
    return *out;
}

void InputJournal::pre_step(Trial& trial) {
    const std::int64_t k = trial.step_index();
    if (k == last_step_) return;
    sink_.step_inputs(trial, k, take(k % resim::kHashEverySteps == 0 ? &trial : nullptr));
    pending_.clear();
    last_step_ = k;
}

void InputJournal::finished(Trial& trial) {
    const bool own = trial.step_index() != last_step_;
    sink_.end_inputs(trial, own, take(&trial));
    pending_.clear();
    last_step_ = trial.step_index();
}

ResimRecorder::ResimRecorder(const std::string& path, ResimHeader header)
    : step_channel_(Channels(header.channel_prefix).resim_step()), end_channel_(Channels(header.channel_prefix).resim_end()),
      writer_(path), journal_(*this) {
    const std::string text = header.to_json();
    writer_.write(Channels(header.channel_prefix).resim_header(), text.data(), text.size(), 0, {});
}

void ResimRecorder::step_inputs(const Trial& trial, std::int64_t step, const std::vector<std::uint8_t>& inputs) {
    compact_log::EventHint hint;
    hint.snapshot = true;
    hint.step = step;
    hint.sim_time_s = trial.sim().sim_time_s();
    hint.util_final = trial.sim().metric().util_final();
    writer_.write(step_channel_, inputs.data(), inputs.size(), static_cast<std::int64_t>(hint.sim_time_s * 1e6 + 0.5), hint);
}

void ResimRecorder::end_inputs(const Trial& trial, bool step_of_its_own, const std::vector<std::uint8_t>& inputs) {
    if (step_of_its_own) {
        step_inputs(trial, trial.step_index(), inputs);
        return;
    }
    writer_.write(end_channel_, inputs.data(), inputs.size(), static_cast<std::int64_t>(trial.sim().sim_time_s() * 1e6 + 0.5), {});
}

}  // namespace troupe
