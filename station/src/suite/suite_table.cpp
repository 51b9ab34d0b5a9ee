#include "suite/suite_table.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "nbv/drivers/sim/pose_errors.hpp"

namespace nbv::station {
namespace {

using nlohmann::json;

std::optional<json> read_json(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) return std::nullopt;
    try {
        return json::parse(in);
    } catch (const json::exception&) {
        return std::nullopt;
    }
}

std::string world_cases(const json& c) {
    std::string out;
    auto add = [&](bool on, const char* name) {
        if (on) out += (out.empty() ? "" : " ") + std::string(name);
    };
    add(c.value("floor_slab", false), "slab");
    add(c.value("furniture_beside_door", false), "beside-door");
    add(c.value("hall_wider_than_range", false), "hall>8m");
    add(c.value("corridor_over_30m", false), "corridor>30m");
    add(c.value("slanted_walls", false), "slanted");
    add(c.value("turned", false), "turned");
    return out.empty() ? "-" : out;
}

/// Per image, in the order they were taken (truth.json), the distinct robot positions so far.
std::vector<int> stops_by_image(const std::vector<drivers::TruthPose>& truth) {
    std::vector<int> out(truth.size(), 0);
    const std::vector<drivers::Stop> stops = drivers::stops_of(truth);
    for (std::size_t k = 0; k < stops.size(); ++k) {
        for (std::size_t i = stops[k].first; i <= stops[k].last; ++i) out[i] = static_cast<int>(k + 1);
    }
    return out;
}

/// The stops until completeness first reached `share`; empty where it never did.
std::optional<int> stops_to(const json& completeness_by_image, const std::vector<int>& stops, double share) {
    for (std::size_t k = 0; k < completeness_by_image.size() && k < stops.size(); ++k) {
        if (completeness_by_image[k].get<double>() >= share) return stops[k];
    }
    return std::nullopt;
}

/// True door centres in the world frame (the plan turned by the world's turn).
std::vector<std::pair<double, double>> true_doors(const json& world) {
    const double turn = world.value("turn_deg", 0.0) * M_PI / 180.0;
    std::vector<std::pair<double, double>> out;
    for (const auto& d : world.at("doors")) {
        const auto& o = d.at("opening_m");
        const double x = 0.5 * (o[0].get<double>() + o[2].get<double>()), y = 0.5 * (o[1].get<double>() + o[3].get<double>());
        out.emplace_back(std::cos(turn) * x - std::sin(turn) * y, std::sin(turn) * x + std::cos(turn) * y);
    }
    return out;
}

void read_summary(const json& s, const json& world, SuiteRow& row) {
    row.finished = s.value("finished", false);
    row.end_reason = s.value("end_reason", "");
    row.images = s.value("scans", 0);
    row.path_m = s.value("path_length_m", 0.0);
    row.mission_min = s.value("mission_time_s", 0.0) / 60.0;
    row.wall_s = s.value("compute_time_s", 0.0);
    const auto doors = true_doors(world);
    row.doors_true = static_cast<int>(doors.size());
    for (const auto& d : s.at("doors")) {
        ++row.doors_found;
        row.doors_used += d.value("used", false);
        const double x = d.at("position")[0].get<double>(), y = d.at("position")[1].get<double>();
        const bool real = std::any_of(doors.begin(), doors.end(),
                                      [&](const auto& t) { return std::hypot(t.first - x, t.second - y) < 0.6; });
        row.doors_false += !real;
    }
    int rooms = 0, floors = 0;
    for (const auto& r : s.at("rooms")) (r.value("kind", "") == "floor" ? floors : rooms) += 1;
    row.rooms = std::to_string(rooms) + " rooms, " + std::to_string(floors) + " floors";
}

}  // namespace

SuiteRow read_suite_row(int world, std::uint64_t seed, int explore_exit, const SuiteRunFiles& files) {
    SuiteRow row;
    row.world = world;
    row.seed = seed;
    row.explore_exit = explore_exit;
    const auto w = read_json(files.world_json);
    if (!w) {
        row.error = "no world.json";
        return row;
    }
    row.shape = w->value("corridor", "?");
    row.area_m2 = w->value("floor_area_m2", 0.0);
    row.cases = world_cases(w->value("cases", json::object()));
    if (const auto cover = read_json(files.cover_json)) {
        if (cover->contains("positions_for") && cover->at("positions_for").contains("0.95")) {
            row.greedy_stops = cover->at("positions_for").at("0.95").get<int>();
        }
    }
    const auto summary = read_json(files.session / "summary.json");
    if (!summary) {
        row.error = "no summary.json (explore exit " + std::to_string(explore_exit) + ")";
        return row;
    }
    try {
        read_summary(*summary, *w, row);
        std::vector<int> stops;
        if (std::filesystem::exists(files.session / "truth.json")) {
            stops = stops_by_image(drivers::read_truth_json(files.session / "truth.json"));
        }
        row.stops = stops.empty() ? 0 : stops.back();
        const auto e = read_json(files.evaluation_json);
        if (!e) {
            row.error = "no evaluation";
            return row;
        }
        row.completeness = e->at("completeness").get<double>();
        row.outliers = e->at("accuracy").at("share_beyond").get<double>();
        if (e->contains("unregistered_images")) row.unregistered = e->at("unregistered_images").get<int>();
        if (e->contains("completeness_by_image")) row.stops_to_95 = stops_to(e->at("completeness_by_image"), stops, 0.95);
        if (e->contains("pose_error") && !e->at("pose_error").is_null()) {
            row.max_pose_m = e->at("pose_error").at("max_m").get<double>();
            row.median_pose_m = e->at("pose_error").at("median_m").get<double>();
            if (e->at("pose_error").contains("model_max_m")) row.model_max_pose_m = e->at("pose_error").at("model_max_m").get<double>();
        }
    } catch (const json::exception& ex) {
        row.error = std::string("malformed run files: ") + ex.what();
    } catch (const drivers::FileError& ex) {
        row.error = ex.what();
    }
    return row;
}

}  // namespace nbv::station
