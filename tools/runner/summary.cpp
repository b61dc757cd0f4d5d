#include "summary.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace troupe::run {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
const char* kColourNames[] = {"red", "green", "blue"};

std::string fixed(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

// A horizon as a column name part: 1800 -> "1800s".
std::string horizon_name(double h) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%gs", h);
    return buf;
}

double mean(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// Sample standard deviation (n - 1); 0 for fewer than two values.
double sd(const std::vector<double>& v) {
    if (v.size() < 2) return 0.0;
    const double m = mean(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
}

std::string cell_of(const TrialRecord& r) {
    return cell_name(r.world_name, r.algorithm, r.params, r.robots, r.condition, r.reading, r.layout);
}

// The columns that tell cells apart beyond world, algorithm and team size:
// params, and condition, reading and layout where the experiment names them.
template <class Rows>
std::vector<std::string> axis_columns(const Rows& rows) {
    std::vector<std::string> out{"params"};
    auto any = [&](auto field) { return std::any_of(rows.begin(), rows.end(), [&](const auto& r) { return !(r.*field).empty(); }); };
    using Row = typename Rows::value_type;
    if (any(&Row::condition)) out.push_back("condition");
    if (any(&Row::reading)) out.push_back("reading");
    if (any(&Row::layout)) out.push_back("layout");
    return out;
}

// A cell's value in one of those columns; the world's own layout is "own", an unnamed entry "-".
template <class Row>
std::string axis_value(const Row& r, const std::string& column) {
    const std::string& v = column == "condition" ? r.condition : column == "reading" ? r.reading
                         : column == "layout"    ? r.layout    : r.params;
    return !v.empty() ? v : column == "layout" ? "own" : "-";
}

template <class Rows>
std::set<double> horizons_of(const Rows& rows) {
    std::set<double> out;
    for (const auto& r : rows)
        for (const auto& [h, v] : r) out.insert(h);
    return out;
}

// "" when res holds what every trial's results file holds, else what is missing.
std::string results_problem(const json& res) {
    static const std::set<std::string> outcomes{"done", "truncated", "ended", "interrupted"};
    if (!res.is_object()) return "results.json is not an object";
    if (!res.contains("status") || !res["status"].is_string() || !outcomes.count(res["status"].get<std::string>()))
        return "results.json has no trial status";
    for (const char* key : {"util_final", "steps", "sim_time_s"})
        if (!res.contains(key) || !res[key].is_number()) return std::string("results.json has no number ") + key;
    if (!res.contains("deposits") || !res["deposits"].is_array()) return "results.json has no deposits";
    if (!res.contains("colours") || !res["colours"].is_object()) return "results.json has no colours";
    for (const char* colour : kColourNames) {
        const json& c = res["colours"].contains(colour) ? res["colours"][colour] : json();
        if (!c.is_object() || !c.contains("home") || !c["home"].is_number_integer() || !c.contains("total") ||
            !c["total"].is_number_integer())
            return std::string("results.json has no count of ") + colour + " pucks";
    }
    return "";
}

void read_results(const json& res, TrialRecord& r) {
    r.outcome = res.value("status", "");
    r.util_final = res.value("util_final", 0.0);
    r.steps = res.value("steps", 0L);
    r.sim_time_s = res.value("sim_time_s", 0.0);
    r.wall_time_s = res.value("wall_time_s", 0.0);
    const double dt = res.value("time_step_s", 0.1);
    for (int c = 0; c < 3; ++c) {
        r.home[c] = res["colours"][kColourNames[c]]["home"];
        r.total[c] = res["colours"][kColourNames[c]]["total"];
        r.pucks_home += r.home[c];
    }
    int deposited[3] = {0, 0, 0};
    for (const auto& d : res["deposits"]) {
        const std::string colour = d["colour"];
        const int c = colour == "red" ? 0 : colour == "green" ? 1 : 2;
        for (int earlier = 0; earlier < c; ++earlier)
            if (deposited[earlier] < r.total[earlier]) { ++r.out_of_order; break; }
        ++deposited[c];
        r.last_deposit_s = d["step"].get<double>() * dt;
    }
    if (res.contains("util_at"))
        for (const auto& u : res["util_at"])
            if (u["util_final"].is_number()) r.util_at[u["horizon_s"].get<double>()] = u["util_final"].get<double>();
    if (res.contains("longest_without_deposit")) {
        r.longest_gap_s = res["longest_without_deposit"].value("s", 0.0);
        r.stalled = res["longest_without_deposit"].value("flagged", false);
    }
    if (res.contains("robots") && res["robots"].is_array())
        for (const auto& robot : res["robots"]) {
            r.grasps += robot.value("grasps", 0);
            r.drops_outside_home += robot.value("drops_outside_home", 0);
        }
}

}  // namespace

TrialRecord read_trial(const std::string& dir) {
    TrialRecord r;
    r.dir = dir;
    std::ifstream meta_in(fs::path(dir) / "trial.json");
    const json meta = json::parse(meta_in);
    r.key = meta.at("key");
    r.index = meta.at("index");
    r.world_name = meta.at("world_name");
    r.algorithm = meta.at("algorithm");
    const std::string params = meta.at("params");
    r.params = params.empty() ? "default" : fs::path(params).filename().string();
    r.trial = meta.at("trial");
    r.seed = meta.at("seed");
    r.robots = meta.at("robots");
    r.run_status = meta.at("status");
    r.reason = meta.at("reason");
    r.engine = meta.value("engine", "lcm");
    r.condition = meta.value("condition", "");
    r.reading = meta.value("reading", "");
    r.layout = meta.value("layout", "");
    // A trial that reported holds a whole results file: one cut short (a full disk, a copy
    // interrupted) makes the trial not done, so it is re-run or replaced, never counted as 0.
    std::string damage;
    std::ifstream res_in(fs::path(dir) / "results.json");
    const json res = res_in ? json::parse(res_in, nullptr, false) : json(json::value_t::discarded);
    if (!res_in) damage = "no results.json";
    else if (res.is_discarded()) damage = "results.json does not parse (cut short?)";
    else damage = results_problem(res);
    if (damage.empty()) {
        try {
            read_results(res, r);
        } catch (const json::exception& e) {
            damage = std::string("results.json: ") + e.what();
        }
    }
    if (!damage.empty() && r.ok()) {
        r.run_status = "failed";
        r.reason = "trial.json says ok but " + damage;
        r.damaged = true;
    }
    return r;
}

std::vector<TrialRecord> read_trials(const std::string& root) {
    std::vector<TrialRecord> out;
    const fs::path trials = fs::path(root) / "trials";
    if (!fs::exists(trials)) return out;
    for (const auto& entry : fs::directory_iterator(trials)) {
        if (!entry.is_directory() || !fs::exists(entry.path() / "trial.json")) continue;
        if (entry.path().extension() == ".partial") continue;
        try {
            out.push_back(read_trial(entry.path().string()));
        } catch (const std::exception&) {
            // A folder that is not a finished trial: left out of the summary.
        }
    }
    std::sort(out.begin(), out.end(), [](const TrialRecord& a, const TrialRecord& b) {
        return std::tie(a.index, a.key) < std::tie(b.index, b.key);
    });
    return out;
}

std::vector<CellSummary> summarise(const std::vector<TrialRecord>& records, const std::map<std::string, int>& expected) {
    std::vector<CellSummary> cells;
    std::map<std::string, std::size_t> at;
    std::map<std::string, std::vector<const TrialRecord*>> ok;
    for (const TrialRecord& r : records) {
        const std::string c = cell_of(r);
        if (!at.count(c)) {
            at[c] = cells.size();
            CellSummary cell;
            cell.world_name = r.world_name;
            cell.algorithm = r.algorithm;
            cell.params = r.params;
            cell.robots = r.robots;
            cell.condition = r.condition;
            cell.reading = r.reading;
            cell.layout = r.layout;
            cells.push_back(cell);
        }
        CellSummary& s = cells[at[c]];
        if (r.ok()) { ++s.ok; ok[c].push_back(&r); }
        else ++s.failed;
    }
    for (CellSummary& s : cells) {
        const std::string c = cell_name(s.world_name, s.algorithm, s.params, s.robots, s.condition, s.reading, s.layout);
        const auto e = expected.find(c);
        s.expected = e != expected.end() ? e->second : s.ok + s.failed;
        std::vector<double> util, home, last, order, finish;
        std::map<double, std::vector<double>> util_at;
        for (const TrialRecord* r : ok[c]) {
            // Truncated trials count as they stand: their pucks not home add nothing (SPEC section 6).
            util.push_back(r->util_final);
            home.push_back(r->pucks_home);
            if (r->last_deposit_s >= 0) last.push_back(r->last_deposit_s);
            order.push_back(r->out_of_order);
            if (r->outcome == "done") { ++s.done; finish.push_back(r->sim_time_s); }
            if (r->outcome == "truncated") ++s.truncated;
            if (r->stalled) ++s.stalled;
            for (const auto& [h, v] : r->util_at) util_at[h].push_back(v);
        }
        s.util_mean = mean(util);
        s.util_sd = sd(util);
        s.pucks_home_mean = mean(home);
        s.last_deposit_s_mean = mean(last);
        s.out_of_order_mean = mean(order);
        s.finish_s_mean = finish.empty() ? -1.0 : mean(finish);
        for (const auto& [h, v] : util_at) s.util_at_mean[h] = mean(v);
    }
    return cells;
}

std::string trials_csv(const std::vector<TrialRecord>& records) {
    std::vector<std::map<double, double>> at;
    for (const TrialRecord& r : records) at.push_back(r.util_at);
    const std::set<double> horizons = horizons_of(at);
    std::ostringstream o;
    o << "world,algorithm,params,condition,reading,layout,trial,seed,robots,status,util_final";
    for (double h : horizons) o << ",util_" << horizon_name(h);
    o << ",red_home,green_home,blue_home,pucks_home,last_deposit_s,longest_gap_s,stalled,out_of_order,grasps,"
         "drops_outside_home,steps,sim_time_s,wall_time_s,engine,key,reason\n";
    for (const TrialRecord& r : records) {
        o << r.world_name << ',' << r.algorithm << ',' << r.params << ',' << r.condition << ',' << r.reading << ','
          << r.layout << ',' << r.trial << ',' << r.seed
          << ',' << r.robots << ',' << r.status() << ',' << fixed(r.util_final, 4);
        for (double h : horizons) o << ',' << (r.util_at.count(h) ? fixed(r.util_at.at(h), 4) : "");
        o << ',' << r.home[0] << ',' << r.home[1] << ',' << r.home[2] << ',' << r.pucks_home << ','
          << fixed(r.last_deposit_s, 1) << ',' << fixed(r.longest_gap_s, 1) << ',' << (r.stalled ? 1 : 0) << ','
          << r.out_of_order << ',' << r.grasps << ',' << r.drops_outside_home << ',' << r.steps << ','
          << fixed(r.sim_time_s, 1) << ',' << fixed(r.wall_time_s, 3) << ',' << r.engine << ',' << r.key << ",\""
          << r.reason << "\"\n";
    }
    return o.str();
}

std::string summary_csv(const std::vector<CellSummary>& cells) {
    std::vector<std::map<double, double>> at;
    for (const CellSummary& s : cells) at.push_back(s.util_at_mean);
    const std::set<double> horizons = horizons_of(at);
    std::ostringstream o;
    o << "world,algorithm,params,robots,condition,reading,layout,trials_expected,trials_ok,trials_done,trials_truncated,trials_failed,"
         "util_final_mean,util_final_sd";
    for (double h : horizons) o << ",util_" << horizon_name(h) << "_mean";
    o << ",pucks_home_mean,finish_s_mean,last_deposit_s_mean,stalled_trials,out_of_order_mean\n";
    for (const CellSummary& s : cells) {
        o << s.world_name << ',' << s.algorithm << ',' << s.params << ',' << s.robots << ',' << s.condition << ','
          << s.reading << ',' << s.layout << ',' << s.expected << ',' << s.ok << ',' << s.done << ',' << s.truncated << ',' << s.failed << ','
          << fixed(s.util_mean, 4) << ',' << fixed(s.util_sd, 4);
        for (double h : horizons) o << ',' << (s.util_at_mean.count(h) ? fixed(s.util_at_mean.at(h), 4) : "");
        o << ',' << fixed(s.pucks_home_mean, 2) << ',' << (s.finish_s_mean >= 0 ? fixed(s.finish_s_mean, 1) : "") << ','
          << fixed(s.last_deposit_s_mean, 1) << ',' << s.stalled << ',' << fixed(s.out_of_order_mean, 2) << '\n';
    }
    return o.str();
}

std::string summary_table(const std::vector<CellSummary>& cells) {
    std::ostringstream o;
    char line[320];
    // One column tells the cells apart: params, or the axes the experiment names, joined by '/'.
    std::vector<std::string> axes = axis_columns(cells);
    if (axes.size() > 1) axes.erase(axes.begin());
    auto joined = [&](auto value_of) {
        std::string out;
        for (const std::string& a : axes) out += (out.empty() ? "" : "/") + value_of(a);
        return out;
    };
    const std::string axis = joined([](const std::string& a) { return a; });
    std::snprintf(line, sizeof line, "%-8s %-14s %-16s %6s %6s %9s %16s %9s %9s %10s %9s %8s\n", "world", "algorithm",
                  axis.c_str(), "robots", "trials", "truncated", "Util_Final", "@1800s", "@3600s",
                  "pucks_home", "finish_s", "stalled");
    o << line;
    auto at = [](const CellSummary& s, double h) { return s.util_at_mean.count(h) ? fixed(s.util_at_mean.at(h), 1) : "-"; };
    for (const CellSummary& s : cells) {
        const std::string trials = std::to_string(s.ok) + "/" + std::to_string(s.expected);
        const std::string util = fixed(s.util_mean, 1) + " +- " + fixed(s.util_sd, 1);
        std::snprintf(line, sizeof line, "%-8s %-14s %-16s %6d %6s %9d %16s %9s %9s %10.1f %9s %8d\n", s.world_name.c_str(),
                      s.algorithm.c_str(), joined([&](const std::string& a) { return axis_value(s, a); }).c_str(), s.robots, trials.c_str(), s.truncated, util.c_str(),
                      at(s, 1800).c_str(), at(s, 3600).c_str(), s.pucks_home_mean,
                      s.finish_s_mean >= 0 ? fixed(s.finish_s_mean, 0).c_str() : "-", s.stalled);
        o << line;
    }
    const auto incomplete = std::count_if(cells.begin(), cells.end(), [](const CellSummary& s) { return s.ok < s.expected; });
    const auto flagged = std::count_if(cells.begin(), cells.end(), [](const CellSummary& s) { return s.stalled > 0; });
    o << incomplete << " of " << cells.size() << " cells incomplete; " << flagged << " with a trial flagged for an interval of 1800 s or more without a deposit\n";
    return o.str();
}

std::string summary_markdown(const std::string& title, const std::vector<CellSummary>& cells,
                             const std::vector<TrialRecord>& records, const std::vector<std::string>& figures) {
    std::vector<std::map<double, double>> at;
    for (const CellSummary& s : cells) at.push_back(s.util_at_mean);
    const std::set<double> horizons = horizons_of(at);
    std::ostringstream o;
    o << "# " << title << "\n\n";
    o << "Per cell: trials that ran (of those expected), how many brought every puck home (done) and how many\n"
         "reached the time limit (truncated: their pucks not home add nothing); Util_Final (SPEC section 7), mean ±\n"
         "sample standard deviation; Util_Final as it stood at fixed horizons (a trial done earlier keeps its final\n"
         "value); mean pucks home, simulated time to finish (done trials), deposits made while an earlier colour\n"
         "still had pucks out (out of order), and trials flagged for an interval of 1800 s or more without a\n"
         "deposit while pucks remained (stalled).\n\n";
    const std::vector<std::string> axes = axis_columns(cells);  // params first
    o << "| world | algorithm | params | robots |";
    for (std::size_t i = 1; i < axes.size(); ++i) o << ' ' << axes[i] << " |";
    o << " trials | done | truncated | Util_Final |";
    for (double h : horizons) o << " Util @ " << horizon_name(h) << " |";
    o << " pucks home | finish (s) | out of order | stalled |\n|---|---|---|---|";
    for (std::size_t i = 1; i < axes.size(); ++i) o << "---|";
    o << "---|---|---|---|";
    for (std::size_t i = 0; i < horizons.size(); ++i) o << "---|";
    o << "---|---|---|---|\n";
    for (const CellSummary& s : cells) {
        o << "| " << s.world_name << " | " << s.algorithm << " | " << s.params << " | " << s.robots << " | ";
        for (std::size_t i = 1; i < axes.size(); ++i) o << axis_value(s, axes[i]) << " | ";
        o << s.ok << "/"
          << s.expected << " | " << s.done << " | " << s.truncated << " | " << fixed(s.util_mean, 1) << " ± "
          << fixed(s.util_sd, 1) << " |";
        for (double h : horizons) o << ' ' << (s.util_at_mean.count(h) ? fixed(s.util_at_mean.at(h), 1) : "–") << " |";
        o << ' ' << fixed(s.pucks_home_mean, 1) << " | " << (s.finish_s_mean >= 0 ? fixed(s.finish_s_mean, 0) : "–")
          << " | " << fixed(s.out_of_order_mean, 1) << " | " << (s.stalled > 0 ? "**" + std::to_string(s.stalled) + "**" : "0")
          << " |\n";
    }
    const auto incomplete = std::count_if(cells.begin(), cells.end(), [](const CellSummary& s) { return s.ok < s.expected; });
    o << "\n" << incomplete << " of " << cells.size() << " cells incomplete.\n";

    std::vector<const TrialRecord*> stalled, failed;
    for (const TrialRecord& r : records) {
        if (!r.ok()) failed.push_back(&r);
        else if (r.stalled) stalled.push_back(&r);
    }
    if (!stalled.empty()) {
        o << "\n## Flagged: an interval of 1800 s or more without a deposit\n\n"
             "Each trial's `results.json` says, per robot, what it did (steps and episodes of every behaviour,\n"
             "grasps, drops outside home, deposits), and where every puck ended.\n\n";
        for (const TrialRecord* r : stalled)
            o << "- `" << r->key << "` (" << r->world_name << " " << r->algorithm
              << (r->params == "default" ? "" : " " + r->params) << " trial " << r->trial << "): "
              << fixed(r->longest_gap_s, 0) << " s without a deposit; " << r->status() << " with " << r->pucks_home
              << " pucks home at " << fixed(r->sim_time_s, 0) << " s\n";
    }
    if (!failed.empty()) {
        o << "\n## Failed trials\n\n";
        for (const TrialRecord* r : failed)
            o << "- `" << r->key << "`: " << r->reason << " (log: `" << fs::path(r->dir).filename().string() << "/trial.log`)\n";
    }
    if (!figures.empty()) {
        o << "\n## Figures\n\n";
        for (const std::string& f : figures) o << "![" << f << "](" << f << ")\n";
    }
    return o.str();
}

}  // namespace troupe::run
