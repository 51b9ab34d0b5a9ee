// OperatorLoop's picture of the mission for viewers: the taken images as recorded scans and
// the snapshot (model, grid, paths, proposal) published after every change.
#include "exploration_summary.hpp"
#include "nbv/engine/math/angles.hpp"
#include "web/operator_loop.hpp"

namespace nbv::station {
using nlohmann::json;
namespace {

std::shared_ptr<drivers::RecordedScan> as_recorded(const std::string& name, const ScanMesh& mesh) {
    auto scan = std::make_shared<drivers::RecordedScan>();
    scan->name = name;
    scan->points = mesh.vertices;
    scan->colors = mesh.colors;
    scan->remission = mesh.remission;
    scan->triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
        scan->triangles.emplace_back(static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2]));
    }
    return scan;
}

// The paths the robot was sent along (each proposal's waypoints) and whether it got there.
std::vector<DrivenPath> driven_paths(const std::vector<LogEntry>& log) {
    std::vector<DrivenPath> paths;
    for (std::size_t k = 0; k < log.size(); ++k) {
        if (log[k].event != MissionEvent::Proposal || log[k].waypoints.size() < 2) continue;
        DrivenPath path{log[k].waypoints, false};
        bool executed = false;
        for (std::size_t n = k + 1; n < log.size() && log[n].event != MissionEvent::Proposal; ++n) {
            if (log[n].event != MissionEvent::Outcome) continue;
            executed = true;
            path.completed = log[n].completed;
            break;
        }
        if (executed) paths.push_back(std::move(path));
    }
    return paths;
}

// Whether the 3D view of b would draw the same as a's.
bool same_model(const StationSnapshot& a, const StationSnapshot& b) {
    if (a.images.size() != b.images.size() || a.doors.size() != b.doors.size() || a.paths.size() != b.paths.size()) {
        return false;
    }
    if (!a.robot.translation().isApprox(b.robot.translation(), 1e-9) || std::abs(a.robot.yaw_rad - b.robot.yaw_rad) > 1e-9) {
        return false;
    }
    for (std::size_t i = 0; i < a.images.size(); ++i) {
        if (a.images[i].scan != b.images[i].scan || !a.images[i].T_map_scan.isApprox(b.images[i].T_map_scan, 1e-12)) return false;
    }
    for (std::size_t d = 0; d < a.doors.size(); ++d) {
        if (a.doors[d].used != b.doors[d].used || a.doors[d].refused != b.doors[d].refused ||
            !a.doors[d].position.isApprox(b.doors[d].position, 1e-9)) {
            return false;
        }
    }
    return true;
}

}  // namespace

void OperatorLoop::add_image(const TakenImage& image) {
    if (static_cast<int>(images_.size()) <= image.index) images_.resize(image.index + 1);
    images_[image.index] = as_recorded(image.name, image.scan->mesh);
}

void OperatorLoop::publish() {
    auto s = std::make_shared<StationSnapshot>();
    const ScanMap& map = mission_.map();
    for (std::size_t i = 0; i < map.size() && i < images_.size(); ++i) {
        const MappedScan& m = map.scan(static_cast<int>(i));
        if (images_[i]) s->images.push_back({m.name, m.T_map_scan, m.registered || i == 0, images_[i]});
    }
    s->grid = mission_.grid();
    s->robot = mission_.pose();
    s->robot_description = mission_.robot();
    const ExplorationPlanner& planner = mission_.planner();
    for (const Door& door : planner.doors().doors()) {
        s->doors.push_back({door.center, door.crossing_yaw_rad, door.width_m, door.used, door.refused});
    }
    s->paths = driven_paths(mission_.log());
    json rooms = json::array();
    for (const Space& space : planner.spaces()) {
        rooms.push_back({{"kind", to_string(space.kind)}, {"ring_center", {space.ring_center.x(), space.ring_center.y()}},
                         {"images", space.images.size()}, {"done", space.done}});
    }
    const auto& entries = mission_.log();
    json log = json::array();
    for (std::size_t k = entries.size() > options_.log_tail ? entries.size() - options_.log_tail : 0; k < entries.size(); ++k) {
        json e = to_json(entries[k]);
        e["index"] = k;
        e.erase("waypoints");
        log.push_back(std::move(e));
    }
    int registered = 0;
    for (std::size_t i = 0; i < map.size(); ++i) registered += map.scan(static_cast<int>(i)).registered;
    s->state = {{"station", "live"},
                {"planner", planner.name()},
                {"mode", to_string(planner.mode())},
                {"scans", map.size()},
                {"registered_scans", registered},
                {"max_scans", mission_.max_scans()},
                {"mission_time_s", mission_.mission_time_s()},
                {"path_length_m", mission_.path_length_m()},
                {"refused_motions", mission_.refused_motions()},
                {"robot", robot_json(s->robot, s->grid)},
                {"doors", doors_json(s->doors)},
                {"rooms", rooms},
                {"finished", mission_.finished() && planner.mode() == ExplorationMode::Finished},
                {"end_reason", mission_.end_reason()},
                {"end", to_string(mission_.end())},
                {"log", log},
                {"log_size", entries.size()},
                {"paths", paths_json(s->paths)},
                {"rating_weights", rating_weights_json(to_string(planner.mode()))},
                {"grid", grid_geometry_json(s->grid)},
                {"legend", grid_legend_json()}};
    {
        std::lock_guard lock(mutex_);
        s->version = ++version_;
        s->model_version = snapshot_ && same_model(*snapshot_, *s) ? snapshot_->model_version : s->version;
        snapshot_ = std::move(s);
    }
    changed_.notify_all();
}

std::shared_ptr<const StationSnapshot> OperatorLoop::snapshot() const {
    std::lock_guard lock(mutex_);
    return snapshot_;
}

}  // namespace nbv::station
