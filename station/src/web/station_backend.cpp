#include "web/station_backend.hpp"

#include <cstdio>

#include "nbv/drivers/io/grid_files.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "nbv/engine/math/angles.hpp"

namespace nbv::station {
using nlohmann::json;

json proposal_json(const Proposal& p) {
    const char* kind = p.kind == Proposal::Kind::Scan ? "view" : p.kind == Proposal::Kind::CrossDoor ? "door" : "finish";
    json yaws = json::array();
    for (double y : p.scan_yaws_rad) yaws.push_back(rad_to_deg(y));
    json waypoints = json::array();
    for (const Eigen::Vector2d& w : p.waypoints) waypoints.push_back({w.x(), w.y()});
    json j = {{"kind", kind},
              {"mode", to_string(p.mode)},
              {"goal", {{"x", p.goal.x_m}, {"y", p.goal.y_m}, {"yaw_deg", rad_to_deg(p.goal.yaw_rad)}}},
              {"scan_yaws_deg", yaws},
              {"waypoints", waypoints},
              {"path_length_m", p.path_length_m},
              {"reason", p.reason}};
    if (p.kind == Proposal::Kind::CrossDoor) j["door"] = p.door;
    if (p.view.window_beams > 0) {
        j["rating"] = {{"G", p.view.rating},         {"gain", p.view.gain},
                       {"wall_part", p.view.rating - p.view.gain},
                       {"t_h", p.view.wall_hits},    {"t_u", p.view.unknown_hits},
                       {"window_beams", p.view.window_beams}, {"registrability", p.view.registrability}, {"quality", p.view.quality}};
    }
    return j;
}

RatingParams rating_params_for(const std::string& mode) {
    const NbvParams params;
    return mode == "ExploreFloor" ? params.floor_rating : params.room_rating;
}

json rating_weights_json(const std::string& mode) {
    const RatingParams r = rating_params_for(mode);
    return {{"w_h", r.weight_wall}, {"w_u", r.weight_unknown}, {"d_min_m", r.d_min_m}, {"d_max_m", r.d_max_m},
            {"d_r_m", r.range_m}, {"of", mode == "ExploreFloor" ? "ExploreFloor" : "ExploreRoom"}};
}

json doors_json(const std::vector<SessionDoor>& doors) {
    json out = json::array();
    for (std::size_t d = 0; d < doors.size(); ++d) {
        const SessionDoor& door = doors[d];
        out.push_back({{"id", d}, {"position", {door.position.x(), door.position.y()}},
                       {"orientation_deg", rad_to_deg(door.crossing_yaw_rad)}, {"width_m", door.width_m},
                       {"used", door.used}, {"refused", door.refused}});
    }
    return out;
}

json robot_json(const Pose2& robot, const AttributedGrid& grid) {
    return {{"x", robot.x_m}, {"y", robot.y_m}, {"yaw_deg", rad_to_deg(robot.yaw_rad)}, {"radius_m", grid.config().robot_radius_m}};
}

json grid_geometry_json(const AttributedGrid& grid) {
    return {{"cell_m", grid.config().cell_m},
            {"origin", {grid.origin().x(), grid.origin().y()}},
            {"cols", grid.cols()},
            {"rows", grid.rows()}};
}

json paths_json(const std::vector<DrivenPath>& paths) {
    json out = json::array();
    for (const DrivenPath& path : paths) {
        json waypoints = json::array();
        for (const Eigen::Vector2d& w : path.waypoints) waypoints.push_back({w.x(), w.y()});
        out.push_back({{"waypoints", waypoints}, {"completed", path.completed}});
    }
    return out;
}

json grid_legend_json() {
    json legend = json::array();
    for (const drivers::GridLegendEntry& e : drivers::grid_attribute_legend()) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "#%02x%02x%02x", e.bgr[2], e.bgr[1], e.bgr[0]);
        legend.push_back({{"name", e.name}, {"color", hex}});
    }
    return legend;
}

}  // namespace nbv::station
