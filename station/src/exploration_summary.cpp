#include "exploration_summary.hpp"

#include "nbv/engine/exploration/remaining_unknown.hpp"
#include "nbv/engine/math/angles.hpp"

namespace nbv::station {

using nlohmann::json;

namespace {

json xy(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }
json pose_json(const Pose2& p) { return {{"x", p.x_m}, {"y", p.y_m}, {"yaw_deg", rad_to_deg(p.yaw_rad)}}; }

}  // namespace

json to_json(const LogEntry& e) {
    json j = {{"t_s", e.mission_time_s}, {"mode", to_string(e.mode)}, {"event", to_string(e.event)}, {"text", e.text}};
    if (e.event == MissionEvent::Outcome) j["completed"] = e.completed;
    if (e.event == MissionEvent::Proposal) {
        j["goal"] = pose_json(e.goal);
        j["path_length_m"] = e.path_length_m;
        json waypoints = json::array();
        for (const Eigen::Vector2d& w : e.waypoints) waypoints.push_back({w.x(), w.y()});
        j["waypoints"] = waypoints;
        if (e.view.window_beams > 0) {
            j["rating"] = {{"G", e.view.rating}, {"gain", e.view.gain}, {"t_h", e.view.wall_hits},
                           {"t_u", e.view.unknown_hits}, {"window_beams", e.view.window_beams},
                           {"registrability", e.view.registrability}, {"quality", e.view.quality}};
        }
    }
    return j;
}

json exploration_summary(const Mission& mission, const RunFacts& facts) {
    const ExplorationPlanner& planner = mission.planner();
    json rooms = json::array();
    for (const Space& s : planner.spaces()) {
        rooms.push_back({{"kind", to_string(s.kind)}, {"ring_center", xy(s.ring_center)},
                         {"unreflected_share", s.unreflected_share}, {"images", s.images},
                         {"done", s.done}, {"done_reason", s.done_reason}});
    }
    json doors = json::array();
    for (const Door& d : planner.doors().doors()) {
        doors.push_back({{"position", xy(d.center)}, {"orientation_deg", rad_to_deg(d.crossing_yaw_rad)},
                         {"width_m", d.width_m}, {"used", d.used}, {"refused", d.refused}});
    }
    json blacklist = json::array();
    for (const Blacklisted& b : planner.blacklist()) {
        blacklist.push_back({{"position", xy(b.position)}, {"radius_m", b.radius_m}, {"reason", b.reason}});
    }
    int registered = 0;
    for (std::size_t i = 0; i < mission.map().size(); ++i) registered += mission.map().scan(static_cast<int>(i)).registered;
    json log = json::array();
    for (const LogEntry& e : mission.log()) log.push_back(to_json(e));
    const bool finished = planner.mode() == ExplorationMode::Finished && mission.finished();
    const RemainingUnknown left = remaining_unknown(mission.grid(), mission.pose().translation());
    const json remaining = {{"frontiers", left.frontiers},
                            {"frontier_m", left.frontier_m},
                            {"reachable_frontiers", left.reachable_frontiers},
                            {"reachable_frontier_m", left.reachable_frontier_m}};
    return {{"format", "nbv-exploration-summary"},
            {"version", 1},
            {"planner", planner.name()},
            {"world", facts.world},
            {"start", pose_json(facts.start)},
            {"seed", facts.seed},
            {"robot", facts.robot},
            {"finished", finished},
            {"end", to_string(mission.end())},
            {"end_reason", mission.end_reason()},
            {"remaining", remaining},
            {"scans", mission.map().size()},
            {"registered_scans", registered},
            {"path_length_m", mission.path_length_m()},
            {"mission_time_s", mission.mission_time_s()},
            {"compute_time_s", facts.compute_time_s},
            {"refused_motions", mission.refused_motions()},
            {"proposals", mission.proposals_executed()},
            {"final_pose", pose_json(mission.pose())},
            {"rooms", rooms},
            {"doors", doors},
            {"blacklist", blacklist},
            {"log", log}};
}

}  // namespace nbv::station
