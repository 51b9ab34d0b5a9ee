#include "checkpoint_json.hpp"

#include <cmath>
#include <limits>

#include "cli_support.hpp"
#include "json_numbers.hpp"
#include "nbv/engine/exploration/mission.hpp"

namespace nbv::station {

using nlohmann::json;

json pose2_json(const Pose2& p) { return json::array({p.x_m, p.y_m, p.yaw_rad}); }
Pose2 pose2_from_json(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

namespace {

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number_from(const json& j) {
    return j.is_null() ? std::numeric_limits<double>::infinity() : j.get<double>();
}

template <typename Matrix>
json matrix(const Matrix& m) {
    json out = json::array();
    for (int r = 0; r < m.rows(); ++r) {
        for (int c = 0; c < m.cols(); ++c) out.push_back(m(r, c));
    }
    return out;
}
template <typename Matrix>
void matrix_from(const json& j, Matrix& m) {
    if (!j.is_array() || j.size() != static_cast<std::size_t>(m.rows() * m.cols())) {
        throw std::invalid_argument("a matrix of " + std::to_string(m.rows() * m.cols()) + " numbers expected");
    }
    for (int r = 0; r < m.rows(); ++r) {
        for (int c = 0; c < m.cols(); ++c) m(r, c) = j.at(static_cast<std::size_t>(r * m.cols() + c)).get<double>();
    }
}
json isometry(const Eigen::Isometry3d& T) { return matrix(T.matrix()); }
Eigen::Isometry3d isometry_from(const json& j) {
    Eigen::Matrix4d m;
    matrix_from(j, m);
    Eigen::Isometry3d T;
    T.matrix() = m;
    return T;
}
json xy(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }
Eigen::Vector2d xy_from(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }

template <typename T, typename F>
json list(const std::vector<T>& items, F&& f) {
    json out = json::array();
    for (const T& item : items) out.push_back(f(item));
    return out;
}
template <typename T, typename F>
std::vector<T> list_from(const json& j, F&& f) {
    if (!j.is_array()) throw std::invalid_argument("a list expected");
    std::vector<T> out;
    for (const json& item : j) out.push_back(f(item));
    return out;
}

/// The enum value whose name to_string gives, among the first `count`.
template <typename Enum>
Enum enum_from(const json& j, int count, const char* what) {
    const std::string name = j.get<std::string>();
    for (int k = 0; k < count; ++k) {
        if (name == to_string(static_cast<Enum>(k))) return static_cast<Enum>(k);
    }
    throw std::invalid_argument(std::string("unknown ") + what + " '" + name + "'");
}

json constraint(const PoseConstraint& c) {
    return {{"a", c.a}, {"b", c.b}, {"T_a_b", isometry(c.T_a_b)}, {"information", matrix(c.information)},
            {"source", static_cast<int>(c.source)}};
}
PoseConstraint constraint_from(const json& j) {
    PoseConstraint c;
    c.a = json_int(j.at("a")), c.b = json_int(j.at("b"));
    c.T_a_b = isometry_from(j.at("T_a_b"));
    matrix_from(j.at("information"), c.information);
    const int source = json_int(j.at("source"));
    if (source < 0 || source > static_cast<int>(PoseConstraint::Source::LoopClosure)) throw std::invalid_argument("unknown constraint source");
    c.source = static_cast<PoseConstraint::Source>(source);
    return c;
}

json image(const MappedScanRecord& r) {
    json j = {{"name", r.name}, {"T_map_scan", isometry(r.T_map_scan)}, {"T_map_scan_guess", isometry(r.T_map_scan_guess)},
              {"registered", r.registered}, {"failure", r.failure}, {"model_images", r.model_images}};
    if (r.limit) {
        j["limit"] = {{"translation_m", number(r.limit->translation_m)}, {"rotation_rad", number(r.limit->rotation_rad)},
                      {"tilt_rad", number(r.limit->tilt_rad)}, {"planar_covariance", matrix(r.limit->planar_covariance)},
                      {"max_planar_sigmas", number(r.limit->max_planar_sigmas)}};
    }
    return j;
}
MappedScanRecord image_from(const json& j) {
    MappedScanRecord r;
    r.name = j.at("name").get<std::string>();
    if (r.name.empty() || r.name.find_first_of("/\\") != std::string::npos || r.name[0] == '.') {
        throw std::invalid_argument("image name '" + r.name + "' is no file name");
    }
    r.T_map_scan = isometry_from(j.at("T_map_scan"));
    r.T_map_scan_guess = isometry_from(j.at("T_map_scan_guess"));
    r.registered = j.at("registered").get<bool>();
    r.failure = j.at("failure").get<std::string>();
    r.model_images = json_ints(j.at("model_images"));
    if (j.contains("limit")) {
        const json& l = j["limit"];
        CorrectionLimit limit;
        limit.translation_m = number_from(l.at("translation_m"));
        limit.rotation_rad = number_from(l.at("rotation_rad"));
        limit.tilt_rad = number_from(l.at("tilt_rad"));
        matrix_from(l.at("planar_covariance"), limit.planar_covariance);
        limit.max_planar_sigmas = number_from(l.at("max_planar_sigmas"));
        r.limit = limit;
    }
    return r;
}

json log_entry(const LogEntry& e) {
    const ViewRating& v = e.view;
    return {{"t_s", e.mission_time_s}, {"mode", to_string(e.mode)}, {"event", to_string(e.event)}, {"text", e.text},
            {"completed", e.completed}, {"goal", pose2_json(e.goal)}, {"path_length_m", e.path_length_m},
            {"waypoints", list(e.waypoints, xy)},
            {"view", {v.rating, v.gain, v.wall_hits, v.unknown_hits, v.window_beams, v.registrability, v.quality}}};
}
LogEntry log_entry_from(const json& j) {
    LogEntry e;
    e.mission_time_s = j.at("t_s").get<double>();
    e.mode = enum_from<ExplorationMode>(j.at("mode"), static_cast<int>(ExplorationMode::Finished) + 1, "mode");
    e.event = enum_from<MissionEvent>(j.at("event"), static_cast<int>(MissionEvent::Device) + 1, "event");
    e.text = j.at("text").get<std::string>();
    e.completed = j.at("completed").get<bool>();
    e.goal = pose2_from_json(j.at("goal"));
    e.path_length_m = j.at("path_length_m").get<double>();
    e.waypoints = list_from<Eigen::Vector2d>(j.at("waypoints"), xy_from);
    const json& v = j.at("view");
    e.view = {v.at(0).get<double>(), v.at(1).get<double>(), json_int(v.at(2)), json_int(v.at(3)),
              json_int(v.at(4)), v.at(5).get<double>(), v.at(6).get<double>()};
    return e;
}

PlannerCheckpoint planner_from(const json& j) {
    PlannerCheckpoint p;
    p.mode = enum_from<ExplorationMode>(j.at("mode"), static_cast<int>(ExplorationMode::Finished) + 1, "mode");
    p.spaces = list_from<Space>(j.at("spaces"), [](const json& s) {
        Space space;
        space.kind = enum_from<SpaceKind>(s.at("kind"), 2, "space kind");
        space.ring_center = xy_from(s.at("ring_center"));
        space.unreflected_share = s.at("unreflected_share").get<double>();
        space.images = json_ints(s.at("images"));
        space.done = s.at("done").get<bool>();
        space.done_reason = s.at("done_reason").get<std::string>();
        return space;
    });
    p.doors = list_from<Door>(j.at("doors"), [](const json& d) {
        Door door;
        door.center = xy_from(d.at("center"));
        door.crossing_yaw_rad = d.at("crossing_yaw_rad").get<double>();
        door.width_m = d.at("width_m").get<double>();
        door.used = d.at("used").get<bool>();
        door.refused = d.at("refused").get<bool>();
        return door;
    });
    p.blacklist = list_from<Blacklisted>(j.at("blacklist"), [](const json& b) {
        return Blacklisted{xy_from(b.at("position")), b.at("radius_m").get<double>(), b.at("reason").get<std::string>()};
    });
    p.failures = list_from<std::pair<Eigen::Vector2d, int>>(j.at("failures"), [](const json& f) {
        return std::make_pair(xy_from(f.at("position")), json_int(f.at("tries")));
    });
    p.door_failures = json_ints(j.at("door_failures"));
    p.view_positions = list_from<Eigen::Vector2d>(j.at("view_positions"), xy_from);
    p.first_ring_images = json_int(j.at("first_ring_images"));
    p.current_space = json_int(j.at("current_space"));
    p.ring_images = json_ints(j.at("ring_images"));
    p.ring_unreflected = j.at("ring_unreflected").get<std::vector<double>>();
    p.goals = list_from<Eigen::Vector2d>(j.at("goals"), xy_from);
    p.given_up = list_from<Eigen::Vector2d>(j.at("given_up"), xy_from);
    p.give_up_pending = j.at("give_up_pending").get<bool>();
    return p;
}

}  // namespace

json planner_json(const PlannerCheckpoint& p) {
    return {{"mode", to_string(p.mode)},
            {"spaces", list(p.spaces, [](const Space& s) {
                 return json{{"kind", to_string(s.kind)}, {"ring_center", xy(s.ring_center)},
                             {"unreflected_share", s.unreflected_share}, {"images", s.images},
                             {"done", s.done}, {"done_reason", s.done_reason}};
             })},
            {"doors", list(p.doors, [](const Door& d) {
                 return json{{"center", xy(d.center)}, {"crossing_yaw_rad", d.crossing_yaw_rad},
                             {"width_m", d.width_m}, {"used", d.used}, {"refused", d.refused}};
             })},
            {"blacklist", list(p.blacklist, [](const Blacklisted& b) {
                 return json{{"position", xy(b.position)}, {"radius_m", b.radius_m}, {"reason", b.reason}};
             })},
            {"failures", list(p.failures, [](const std::pair<Eigen::Vector2d, int>& f) {
                 return json{{"position", xy(f.first)}, {"tries", f.second}};
             })},
            {"door_failures", p.door_failures},
            {"view_positions", list(p.view_positions, xy)},
            {"first_ring_images", p.first_ring_images},
            {"current_space", p.current_space},
            {"ring_images", p.ring_images},
            {"ring_unreflected", p.ring_unreflected},
            {"goals", list(p.goals, xy)},
            {"given_up", list(p.given_up, xy)},
            {"give_up_pending", p.give_up_pending}};
}

json checkpoint_json(const MissionCheckpoint& c) {
    return {{"images", list(c.images, image)},
            {"constraints", list(c.constraints, constraint)},
            {"graph_edges", list(c.graph_edges, constraint)},
            {"driven", list(c.driven, [](const std::pair<Eigen::Vector2d, Eigen::Vector2d>& d) {
                 return json::array({d.first.x(), d.first.y(), d.second.x(), d.second.y()});
             })},
            {"bumps", list(c.bumps, xy)},
            {"estimate", pose2_json(c.estimate)},
            {"commanded", pose2_json(c.commanded)},
            {"odometry_since_image", pose2_json(c.odometry_since_image)},
            {"uncertainty", matrix(c.since_anchor.covariance)},
            {"driven_since_anchor_m", c.since_anchor.driven_m},
            {"turned_since_anchor_rad", c.since_anchor.turned_rad},
            {"since_image", matrix(c.since_image.covariance)},
            {"driven_since_image_m", c.since_image.driven_m},
            {"turned_since_image_rad", c.since_image.turned_rad},
            {"log", list(c.log, log_entry)},
            {"path_length_m", c.path_length_m},
            {"image_path_m", c.image_path_m},
            {"refused_motions", c.refused_motions},
            {"executed", c.executed},
            {"mission_time_s", c.mission_time_s},
            {"logged_rejections", list(c.logged_rejections, [](const std::tuple<int, int, int>& t) {
                 return json::array({std::get<0>(t), std::get<1>(t), std::get<2>(t)});
             })},
            {"planner", planner_json(c.planner)}};
}

MissionCheckpoint checkpoint_from_json(const json& j, const std::filesystem::path& file) {
    try {
        MissionCheckpoint c;
        c.images = list_from<MappedScanRecord>(j.at("images"), image_from);
        c.constraints = list_from<PoseConstraint>(j.at("constraints"), constraint_from);
        c.graph_edges = list_from<PoseConstraint>(j.at("graph_edges"), constraint_from);
        c.driven = list_from<std::pair<Eigen::Vector2d, Eigen::Vector2d>>(j.at("driven"), [](const json& d) {
            return std::make_pair(Eigen::Vector2d(d.at(0).get<double>(), d.at(1).get<double>()),
                                  Eigen::Vector2d(d.at(2).get<double>(), d.at(3).get<double>()));
        });
        c.bumps = list_from<Eigen::Vector2d>(j.at("bumps"), xy_from);
        c.estimate = pose2_from_json(j.at("estimate"));
        c.commanded = pose2_from_json(j.at("commanded"));
        c.odometry_since_image = pose2_from_json(j.at("odometry_since_image"));
        matrix_from(j.at("uncertainty"), c.since_anchor.covariance);
        c.since_anchor.driven_m = j.at("driven_since_anchor_m").get<double>();
        c.since_anchor.turned_rad = j.at("turned_since_anchor_rad").get<double>();
        matrix_from(j.at("since_image"), c.since_image.covariance);
        // Checkpoints before these counted the motion since the image from the resume.
        c.since_image.driven_m = j.value("driven_since_image_m", 0.0);
        c.since_image.turned_rad = j.value("turned_since_image_rad", 0.0);
        c.log = list_from<LogEntry>(j.at("log"), log_entry_from);
        c.path_length_m = j.at("path_length_m").get<double>();
        c.image_path_m = j.at("image_path_m").get<std::vector<double>>();
        c.refused_motions = json_int(j.at("refused_motions"));
        c.executed = json_int(j.at("executed"));
        c.mission_time_s = j.at("mission_time_s").get<double>();
        c.logged_rejections = list_from<std::tuple<int, int, int>>(j.at("logged_rejections"), [](const json& t) {
            return std::make_tuple(json_int(t.at(0)), json_int(t.at(1)), json_int(t.at(2)));
        });
        c.planner = planner_from(j.at("planner"));
        return c;
    } catch (const std::exception& e) {  // nlohmann's type and key errors, and ours
        throw InputError(file.string() + ": not a mission checkpoint (" + e.what() + ")");
    }
}

}  // namespace nbv::station
