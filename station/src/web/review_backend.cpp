#include "web/review_backend.hpp"

#include <fstream>
#include <optional>

#include "nbv/drivers/io/scan_files.hpp"

#include "nbv/engine/math/angles.hpp"
#include "render/session_ratings.hpp"

namespace nbv::station {
using nlohmann::json;

ReviewBackend::ReviewBackend(const std::filesystem::path& session) {
    SessionContents contents = load_session_contents(session);
    auto s = std::make_shared<StationSnapshot>();
    s->version = 1;
    s->model_version = 1;
    s->grid = rate_session(contents).grid;
    s->doors = contents.doors;
    s->robot_description = contents.robot;
    s->paths = robot_path(contents);
    const std::vector<Eigen::Vector3d> poses = robot_poses(contents);
    if (!poses.empty()) s->robot = {poses.back().x(), poses.back().y(), poses.back().z()};
    for (drivers::SessionImage& image : contents.images) {
        s->images.push_back({image.pose.name, image.pose.T_map_scan, image.pose.registered,
                             std::make_shared<const drivers::RecordedScan>(std::move(image.scan))});
    }
    json summary = json::object();
    const std::filesystem::path file = session / "summary.json";
    if (const std::optional<std::string> text = drivers::read_optional_file(file)) {
        try {
            summary = json::parse(*text);
        } catch (const std::exception& e) {
            throw drivers::FileError(file.string() + ": not JSON (" + e.what() + ")");
        }
    }
    json log = summary.value("log", json::array());
    for (std::size_t k = 0; k < log.size(); ++k) log[k]["index"] = k, log[k].erase("waypoints");
    const std::string mode = log.empty() ? "Finished" : log.back().value("mode", std::string("Finished"));
    s->state = {{"station", "review"},
                {"session", session.string()},
                {"planner", summary.value("planner", std::string("?"))},
                {"mode", mode},
                {"scans", s->images.size()},
                {"registered_scans", summary.value("registered_scans", 0)},
                {"max_scans", s->images.size()},
                {"mission_time_s", summary.value("mission_time_s", 0.0)},
                {"path_length_m", summary.value("path_length_m", 0.0)},
                {"refused_motions", summary.value("refused_motions", 0)},
                {"robot", robot_json(s->robot, s->grid)},
                {"doors", doors_json(s->doors)},
                {"rooms", summary.value("rooms", json::array())},
                {"finished", summary.value("finished", false)},
                {"end_reason", summary.value("end_reason", std::string("a partial session: no summary.json"))},
                {"log", log},
                {"log_size", log.size()},
                {"paths", paths_json(s->paths)},
                {"rating_weights", rating_weights_json(mode)},
                {"grid", grid_geometry_json(s->grid)},
                {"legend", grid_legend_json()}};
    snapshot_ = std::move(s);
}

json ReviewBackend::state() const {
    json j = snapshot_->state;
    j["version"] = snapshot_->version;
    j["model_version"] = snapshot_->model_version;
    j["phase"] = "review";
    j["paused"] = false;
    j["stop_requested"] = false;
    j["auto"] = false;
    j["pending"] = nullptr;
    return j;
}

std::uint64_t ReviewBackend::wait_for_change(std::uint64_t, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    down_.wait_for(lock, timeout, [&] { return shut_down_; });
    return snapshot_->version;
}

void ReviewBackend::shut_down() {
    {
        std::lock_guard lock(mutex_);
        shut_down_ = true;
    }
    down_.notify_all();
}

}  // namespace nbv::station
