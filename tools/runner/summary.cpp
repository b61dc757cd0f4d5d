#include "summary.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

std::string cell_of(const TrialRecord& r) { return cell_name(r.world_name, r.algorithm, r.params, r.robots); }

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
    r.status = meta.at("status");
    r.reason = meta.at("reason");
    std::ifstream res_in(fs::path(dir) / "results.json");
    if (!res_in) return r;
    const json res = json::parse(res_in, nullptr, false);
    if (res.is_discarded()) return r;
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
            cells.push_back({r.world_name, r.algorithm, r.params, r.robots});
        }
        CellSummary& s = cells[at[c]];
        if (r.status == "ok") { ++s.ok; ok[c].push_back(&r); }
        else ++s.failed;
    }
    for (CellSummary& s : cells) {
        const std::string c = cell_name(s.world_name, s.algorithm, s.params, s.robots);
        const auto e = expected.find(c);
        s.expected = e != expected.end() ? e->second : s.ok + s.failed;
        std::vector<double> util, home, last, order;
        for (const TrialRecord* r : ok[c]) {
            util.push_back(r->util_final);
            home.push_back(r->pucks_home);
            if (r->last_deposit_s >= 0) last.push_back(r->last_deposit_s);
            order.push_back(r->out_of_order);
        }
        s.util_mean = mean(util);
        s.util_sd = sd(util);
        s.pucks_home_mean = mean(home);
        s.last_deposit_s_mean = mean(last);
        s.out_of_order_mean = mean(order);
    }
    return cells;
}

std::string trials_csv(const std::vector<TrialRecord>& records) {
    std::ostringstream o;
    o << "world,algorithm,params,trial,seed,robots,status,util_final,red_home,green_home,blue_home,pucks_home,"
         "last_deposit_s,out_of_order,steps,sim_time_s,wall_time_s,key,reason\n";
    for (const TrialRecord& r : records)
        o << r.world_name << ',' << r.algorithm << ',' << r.params << ',' << r.trial << ',' << r.seed << ',' << r.robots
          << ',' << r.status << ',' << fixed(r.util_final, 4) << ',' << r.home[0] << ',' << r.home[1] << ',' << r.home[2]
          << ',' << r.pucks_home << ',' << fixed(r.last_deposit_s, 1) << ',' << r.out_of_order << ',' << r.steps << ','
          << fixed(r.sim_time_s, 1) << ',' << fixed(r.wall_time_s, 3) << ',' << r.key << ",\"" << r.reason << "\"\n";
    return o.str();
}

std::string summary_csv(const std::vector<CellSummary>& cells) {
    std::ostringstream o;
    o << "world,algorithm,params,robots,trials_expected,trials_ok,trials_failed,util_final_mean,util_final_sd,"
         "pucks_home_mean,last_deposit_s_mean,out_of_order_mean\n";
    for (const CellSummary& s : cells)
        o << s.world_name << ',' << s.algorithm << ',' << s.params << ',' << s.robots << ',' << s.expected << ',' << s.ok
          << ',' << s.failed
          << ',' << fixed(s.util_mean, 4) << ',' << fixed(s.util_sd, 4) << ',' << fixed(s.pucks_home_mean, 2) << ','
          << fixed(s.last_deposit_s_mean, 1) << ',' << fixed(s.out_of_order_mean, 2) << '\n';
    return o.str();
}

std::string summary_table(const std::vector<CellSummary>& cells) {
    std::ostringstream o;
    char line[256];
    std::snprintf(line, sizeof line, "%-8s %-14s %-10s %6s %6s %16s %10s %14s %12s\n", "world", "algorithm", "params",
                  "robots", "trials", "Util_Final", "pucks_home", "last_deposit_s", "out_of_order");
    o << line;
    for (const CellSummary& s : cells) {
        const std::string trials = std::to_string(s.ok) + "/" + std::to_string(s.expected);
        const std::string util = fixed(s.util_mean, 1) + " +- " + fixed(s.util_sd, 1);
        std::snprintf(line, sizeof line, "%-8s %-14s %-10s %6d %6s %16s %10.1f %14.0f %12.1f\n", s.world_name.c_str(),
                      s.algorithm.c_str(), s.params.c_str(), s.robots, trials.c_str(), util.c_str(), s.pucks_home_mean,
                      s.last_deposit_s_mean, s.out_of_order_mean);
        o << line;
    }
    const auto incomplete = std::count_if(cells.begin(), cells.end(), [](const CellSummary& s) { return s.ok < s.expected; });
    o << incomplete << " of " << cells.size() << " cells incomplete\n";
    return o.str();
}

std::string summary_markdown(const std::string& title, const std::vector<CellSummary>& cells,
                             const std::vector<TrialRecord>& records, const std::vector<std::string>& figures) {
    std::ostringstream o;
    o << "# " << title << "\n\n";
    o << "Util_Final (SPEC section 7) per environment and algorithm: mean ± sample standard deviation over the\n"
         "trials that finished; pucks home, simulated time of the last deposit, and deposits made while an earlier\n"
         "colour still had pucks out (out of order), as means.\n\n";
    o << "| world | algorithm | params | robots | trials ok | Util_Final | pucks home | last deposit (s) | out of order |\n";
    o << "|---|---|---|---|---|---|---|---|---|\n";
    for (const CellSummary& s : cells)
        o << "| " << s.world_name << " | " << s.algorithm << " | " << s.params << " | " << s.robots << " | " << s.ok << "/"
          << s.expected
          << " | " << fixed(s.util_mean, 1) << " ± " << fixed(s.util_sd, 1) << " | " << fixed(s.pucks_home_mean, 1)
          << " | " << fixed(s.last_deposit_s_mean, 0) << " | " << fixed(s.out_of_order_mean, 1) << " |\n";
    const auto incomplete = std::count_if(cells.begin(), cells.end(), [](const CellSummary& s) { return s.ok < s.expected; });
    o << "\n" << incomplete << " of " << cells.size() << " cells incomplete.\n";
    std::vector<const TrialRecord*> failed;
    for (const TrialRecord& r : records)
        if (r.status != "ok") failed.push_back(&r);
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
