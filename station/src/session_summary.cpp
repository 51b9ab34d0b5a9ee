#include "session_summary.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "nbv/drivers/io/scan_files.hpp"

namespace nbv::station {

using nlohmann::json;

namespace {

/// `j[key]` where it is there and of the type of `fallback`, `fallback` where it is missing;
/// std::invalid_argument naming the key where it has another type.
template <typename T>
T member(const json& j, const char* key, T fallback) {
    const auto it = j.find(key);
    if (it == j.end() || it->is_null()) return fallback;
    try {
        return it->get<T>();
    } catch (const json::exception&) {
        throw std::invalid_argument(std::string("\"") + key + "\" has the wrong type (" + it->type_name() + ")");
    }
}

const json& list_member(const json& j, const char* key) {
    static const json empty = json::array();
    const auto it = j.find(key);
    if (it == j.end() || it->is_null()) return empty;
    if (!it->is_array()) throw std::invalid_argument(std::string("\"") + key + "\" must be a list");
    return *it;
}

const json& object(const json& j, const char* what) {
    if (!j.is_object()) throw std::invalid_argument(std::string(what) + " must be an object");
    return j;
}

Eigen::Vector2d point(const json& j, const char* what) {
    if (!j.is_array() || j.size() < 2 || !j[0].is_number() || !j[1].is_number()) {
        throw std::invalid_argument(std::string(what) + " must be a list of two numbers");
    }
    const Eigen::Vector2d p(j[0].get<double>(), j[1].get<double>());
    if (!p.allFinite()) throw std::invalid_argument(std::string(what) + " must be finite");
    return p;
}

std::vector<DrivenPath> driven_paths(const json& log) {
    std::vector<DrivenPath> paths;
    for (std::size_t k = 0; k < log.size(); ++k) {
        const json& e = object(log[k], "a log entry");
        if (member<std::string>(e, "event", "") != "proposal" || !e.contains("waypoints")) continue;
        DrivenPath path;
        for (const json& w : list_member(e, "waypoints")) path.waypoints.push_back(point(w, "a waypoint"));
        // Its outcome is the next "outcome" entry. Sessions written before outcomes carried
        // "completed" say it in their text.
        for (std::size_t n = k + 1; n < log.size(); ++n) {
            const json& o = object(log[n], "a log entry");
            if (member<std::string>(o, "event", "") != "outcome") continue;
            path.completed = o.contains("completed") ? member<bool>(o, "completed", false)
                                                     : member<std::string>(o, "text", "").rfind("done", 0) == 0;
            break;
        }
        if (path.waypoints.size() >= 2) paths.push_back(std::move(path));
    }
    return paths;
}

}  // namespace

SessionSummary parse_session_summary(const std::string& text, const std::string& file) {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded()) throw drivers::FileError(file + ": not JSON");
    try {
        object(j, "the summary");
        SessionSummary s;
        s.finished = member<bool>(j, "finished", false);
        s.end = member<std::string>(j, "end", "");
        s.end_reason = member<std::string>(j, "end_reason", "");
        s.path_length_m = member<double>(j, "path_length_m", 0.0);
        s.mission_time_s = member<double>(j, "mission_time_s", 0.0);
        const double refused = member<double>(j, "refused_motions", 0.0);
        if (!(refused >= 0 && refused < 1e9)) throw std::invalid_argument("\"refused_motions\" is no count");
        s.refused_motions = static_cast<int>(refused);
        for (const json& r : list_member(j, "rooms")) {
            object(r, "a room");
            s.rooms.push_back({member<std::string>(r, "kind", "?"), list_member(r, "images").size(),
                               member<std::string>(r, "done_reason", "")});
        }
        for (const json& d : list_member(j, "doors")) {
            object(d, "a door");
            if (!d.contains("position")) throw std::invalid_argument("a door has no \"position\"");
            SessionDoor door;
            door.position = point(d["position"], "a door's \"position\"");
            door.crossing_yaw_rad = member<double>(d, "orientation_deg", 0.0) * M_PI / 180.0;
            door.width_m = member<double>(d, "width_m", 0.0);
            door.used = member<bool>(d, "used", false);
            door.refused = member<bool>(d, "refused", false);
            s.doors.push_back(door);
        }
        const json& log = list_member(j, "log");
        s.paths = driven_paths(log);
        for (const json& e : log) {
            s.log.push_back({member<double>(e, "t_s", 0.0), member<std::string>(e, "mode", ""),
                             member<std::string>(e, "event", ""), member<std::string>(e, "text", "")});
        }
        return s;
    } catch (const std::exception& e) {
        throw drivers::FileError(file + ": " + e.what());
    }
}

GridYaml parse_grid_yaml(const std::string& text, const std::string& file) {
    std::istringstream in(text);
    GridYaml g;
    bool have_resolution = false, have_origin = false;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("resolution:", 0) == 0) {
            have_resolution = static_cast<bool>(std::istringstream(line.substr(11)) >> g.resolution_m);
        } else if (line.rfind("origin:", 0) == 0) {
            std::string rest = line.substr(7);
            for (char& c : rest) {
                if (c == '[' || c == ']' || c == ',') c = ' ';
            }
            have_origin = static_cast<bool>(std::istringstream(rest) >> g.origin.x() >> g.origin.y());
        }
    }
    if (!have_resolution || !have_origin || !(g.resolution_m > 0) || !std::isfinite(g.resolution_m) ||
        !g.origin.allFinite()) {
        throw drivers::FileError(file + ": no usable resolution and origin");
    }
    return g;
}

}  // namespace nbv::station
