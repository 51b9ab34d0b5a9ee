// The suite's table as CSV and Markdown, with the distribution and issue 22's acceptance.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include "suite/suite_table.hpp"

namespace nbv::station {
namespace {

std::string fixed(double v, int digits) {
    char b[64];
    std::snprintf(b, sizeof(b), "%.*f", digits, v);
    return b;
}
std::string opt(const std::optional<double>& v, int digits, double scale = 1.0) {
    return v ? fixed(*v * scale, digits) : "-";
}
std::string csv_text(std::string s) {
    std::replace(s.begin(), s.end(), '"', '\'');
    return "\"" + s + "\"";
}
std::optional<double> ratio(const SuiteRow& r) {
    if (!r.greedy_stops || *r.greedy_stops <= 0) return std::nullopt;
    return static_cast<double>(r.stops) / *r.greedy_stops;
}
/// The stops until 95% against the greedy bound for 95%: like against like.
std::optional<double> ratio_to_95(const SuiteRow& r) {
    if (!r.greedy_stops || *r.greedy_stops <= 0 || !r.stops_to_95) return std::nullopt;
    return static_cast<double>(*r.stops_to_95) / *r.greedy_stops;
}
std::string opt_int(const std::optional<int>& v, const char* none = "") { return v ? std::to_string(*v) : none; }

/// " (N)": the images left unregistered, where the run has any.
std::string unregistered_of(const SuiteRow& r) {
    return r.unregistered && *r.unregistered > 0 ? " (" + std::to_string(*r.unregistered) + ")" : "";
}

std::vector<double> values(const std::vector<SuiteRow>& rows, const std::function<std::optional<double>(const SuiteRow&)>& f) {
    std::vector<double> v;
    for (const SuiteRow& r : rows) {
        if (const auto x = f(r)) v.push_back(*x);
    }
    std::sort(v.begin(), v.end());
    return v;
}
double median(const std::vector<double>& v) {
    if (v.empty()) return NAN;
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Criterion {
    std::string what;
    std::string value;
    bool met = false;
};

std::vector<Criterion> acceptance(const std::vector<SuiteRow>& rows) {
    const double n = std::max<std::size_t>(1, rows.size());
    const double finished = std::count_if(rows.begin(), rows.end(), [](const SuiteRow& r) { return r.finished; }) / n;
    // A run without an evaluation counts as 0% complete and 100% outliers.
    const auto completeness = values(rows, [](const SuiteRow& r) { return std::optional(r.completeness.value_or(0.0)); });
    const auto outliers = values(rows, [](const SuiteRow& r) { return std::optional(r.outliers.value_or(1.0)); });
    const auto pose = values(rows, [](const SuiteRow& r) { return r.max_pose_m; });
    const auto ratios = values(rows, ratio);
    std::vector<Criterion> out;
    out.push_back({"runs Finished >= 95%", fixed(100 * finished, 1) + "%", finished >= 0.95});
    out.push_back({"median completeness >= 97%", fixed(100 * median(completeness), 1) + "%", median(completeness) >= 0.97});
    const double worst = completeness.empty() ? 0.0 : completeness.front();
    out.push_back({"every run's completeness >= 90%", "worst " + fixed(100 * worst, 1) + "%", worst >= 0.90});
    const double most = outliers.empty() ? 1.0 : outliers.back();
    out.push_back({"every run's outliers beyond 10 cm <= 1%", "worst " + fixed(100 * most, 2) + "%", most <= 0.01});
    out.push_back({"median of the runs' max pose errors <= 5 cm",
                   pose.empty() ? "-" : fixed(100 * median(pose), 1) + " cm", !pose.empty() && median(pose) <= 0.05});
    out.push_back({"median stops / greedy 95% bound <= 1.5",
                   ratios.empty() ? "- (no oracle)" : fixed(median(ratios), 2), !ratios.empty() && median(ratios) <= 1.5});
    return out;
}

/// Issue 22's hard cases: every run of a world that holds the case, with its completeness and
/// doors (a case passes when each of its runs does).
void by_case(std::ostream& os, const std::vector<SuiteRow>& rows) {
    os << "\n| case | runs | completeness median / worst | doors true / found / false / used |\n"
          "| --- | --- | --- | --- |\n";
    for (const char* name : {"slab", "beside-door", "hall>8m", "corridor>30m", "slanted", "turned"}) {
        std::vector<SuiteRow> in;
        for (const SuiteRow& r : rows) {
            std::istringstream tokens(r.cases);
            for (std::string t; tokens >> t;) {
                if (t == name) in.push_back(r);
            }
        }
        if (in.empty()) continue;
        const auto completeness = values(in, [](const SuiteRow& r) { return std::optional(r.completeness.value_or(0.0)); });
        int doors[4] = {0, 0, 0, 0};
        for (const SuiteRow& r : in) doors[0] += r.doors_true, doors[1] += r.doors_found, doors[2] += r.doors_false, doors[3] += r.doors_used;
        os << "| " << name << " | " << in.size() << " | " << fixed(100 * median(completeness), 1) << " / "
           << fixed(100 * completeness.front(), 1) << "% | " << doors[0] << " / " << doors[1] << " / " << doors[2] << " / "
           << doors[3] << " |\n";
    }
}

}  // namespace

std::string suite_csv(const std::vector<SuiteRow>& rows) {
    std::ostringstream os;
    os << "world,seed,shape,area_m2,cases,explore_exit,finished,end_reason,images,stops,greedy95,stops_over_greedy,"
          "path_m,mission_min,wall_s,completeness,outliers,max_pose_m,median_pose_m,doors_true,doors_found,"
          "doors_used,doors_false,rooms,error,stops_to_95,unregistered,model_max_pose_m\n";
    for (const SuiteRow& r : rows) {
        os << r.world << ',' << r.seed << ',' << r.shape << ',' << fixed(r.area_m2, 1) << ',' << csv_text(r.cases) << ','
           << r.explore_exit << ',' << (r.finished ? 1 : 0) << ',' << csv_text(r.end_reason) << ',' << r.images << ','
           << r.stops << ',' << (r.greedy_stops ? std::to_string(*r.greedy_stops) : "") << ',' << opt(ratio(r), 2) << ','
           << fixed(r.path_m, 1) << ',' << fixed(r.mission_min, 1) << ',' << fixed(r.wall_s, 0) << ','
           << opt(r.completeness, 4) << ',' << opt(r.outliers, 5) << ',' << opt(r.max_pose_m, 3) << ','
           << opt(r.median_pose_m, 3) << ',' << r.doors_true << ',' << r.doors_found << ',' << r.doors_used << ','
           << r.doors_false << ',' << csv_text(r.rooms) << ',' << csv_text(r.error) << ',' << opt_int(r.stops_to_95)
           << ',' << opt_int(r.unregistered) << ',' << opt(r.model_max_pose_m, 3) << '\n';
    }
    return os.str();
}

std::string suite_markdown(const std::vector<SuiteRow>& rows) {
    std::ostringstream os;
    os << "| world | seed | shape | m² | cases | Finished | images (not registered) | stops (to 95%) / greedy | path m | mission min | wall s "
          "| complete % | > 10 cm % | pose max / median (registered max) cm | doors true / found / used / false | spaces | end |\n"
          "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (const SuiteRow& r : rows) {
        std::string end = r.error.empty() ? r.end_reason : r.error;
        if (end.size() > 70) end = end.substr(0, 67) + "...";
        std::replace(end.begin(), end.end(), '|', '/');
        os << "| " << r.world << " | " << r.seed << " | " << r.shape << " | " << fixed(r.area_m2, 0) << " | " << r.cases
           << " | " << (r.finished ? "yes" : "no") << " | " << r.images << unregistered_of(r) << " | " << r.stops << " ("
           << opt_int(r.stops_to_95, "-") << ") / " << opt_int(r.greedy_stops, "-") << " | " << fixed(r.path_m, 0) << " | "
           << fixed(r.mission_min, 1) << " | " << fixed(r.wall_s, 0) << " | " << opt(r.completeness, 1, 100) << " | "
           << opt(r.outliers, 2, 100) << " | " << opt(r.max_pose_m, 1, 100) << " / " << opt(r.median_pose_m, 1, 100)
           << " (" << opt(r.model_max_pose_m, 1, 100) << ") | " << r.doors_true << " / " << r.doors_found << " / " << r.doors_used << " / " << r.doors_false << " | "
           << r.rooms << " | " << end << " |\n";
    }
    os << "\n| acceptance (issue 22) | today | met |\n| --- | --- | --- |\n";
    for (const Criterion& c : acceptance(rows)) os << "| " << c.what << " | " << c.value << " | " << (c.met ? "yes" : "no") << " |\n";
    const auto to_95 = values(rows, ratio_to_95);
    os << "\nStops until the model first held 95% of the visible surface, against the greedy bound for 95%: "
       << (to_95.empty() ? "-" : "median " + fixed(median(to_95), 2) + ", worst " + fixed(to_95.back(), 2)) << " ("
       << to_95.size() << " runs reached 95%).\n";
    const auto completeness = values(rows, [](const SuiteRow& r) { return r.completeness; });
    by_case(os, rows);
    os << "\n" << rows.size() << " runs; completeness over the " << completeness.size() << " evaluated: median "
       << (completeness.empty() ? "-" : fixed(100 * median(completeness), 1) + "%") << ", worst "
       << (completeness.empty() ? "-" : fixed(100 * completeness.front(), 1) + "%") << ".\n";
    return os.str();
}

}  // namespace nbv::station
