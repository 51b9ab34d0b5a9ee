#include "nbv/drivers/sim/pose_errors.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "../io/parse_support.hpp"

namespace nbv::drivers {

std::vector<TruthPose> read_truth_json(const std::filesystem::path& path) {
    const std::string text = parse::read_all(path);
    std::vector<TruthPose> out;
    try {
        const nlohmann::json doc = nlohmann::json::parse(text);
        if (doc.at("format").get<std::string>() != "nbv-simulator-truth") {
            throw parse::error_at(path, 0, "not a simulator truth file (format)");
        }
        for (const auto& image : doc.at("images")) {
            const Pose2 p{image.at("x").get<double>(), image.at("y").get<double>(),
                          deg_to_rad(image.at("yaw_deg").get<double>())};
            if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.yaw_rad)) {
                throw parse::error_at(path, 0, "a pose that is not finite");
            }
            out.push_back({image.at("name").get<std::string>(), p});
        }
    } catch (const nlohmann::json::exception& e) {
        throw parse::error_at(path, 0, std::string("malformed truth: ") + e.what());
    }
    return out;
}

std::vector<Stop> stops_of(const std::vector<TruthPose>& truth, double within_m) {
    std::vector<Stop> out;
    for (std::size_t i = 0; i < truth.size(); ++i) {
        if (i > 0 && (truth[i].pose.translation() - truth[i - 1].pose.translation()).norm() <= within_m) {
            out.back().last = i;
        } else {
            out.push_back({i, i});
        }
    }
    return out;
}

PoseErrors pose_errors(const std::vector<SessionPose>& estimated, const std::vector<TruthPose>& truth,
                       const Eigen::Isometry3d& T_robot_scanner) {
    std::map<std::string, Pose2> true_of;
    for (const TruthPose& t : truth) true_of[t.name] = t.pose;
    PoseErrors out;
    const Eigen::Isometry3d T_scanner_robot = T_robot_scanner.inverse();
    for (const SessionPose& s : estimated) {
        const auto it = true_of.find(s.name);
        if (it == true_of.end()) continue;
        const Eigen::Isometry3d T_map_robot = s.T_map_scan * T_scanner_robot;
        const Eigen::Vector3d x = T_map_robot.linear().col(0);
        const double yaw = std::atan2(x.y(), x.x());
        ImagePoseError e{s.name, (T_map_robot.translation().head<2>() - it->second.translation()).norm(),
                         std::abs(wrap_angle(yaw - it->second.yaw_rad)), s.registered};
        if (e.position_m > out.max_position_m || out.worst.empty()) out.max_position_m = e.position_m, out.worst = e.name;
        out.max_heading_rad = std::max(out.max_heading_rad, e.heading_rad);
        if (e.registered) out.model_max_position_m = std::max(out.model_max_position_m, e.position_m);
        out.images.push_back(e);
    }
    if (!out.images.empty()) {
        std::vector<double> p;
        for (const ImagePoseError& e : out.images) p.push_back(e.position_m);
        std::nth_element(p.begin(), p.begin() + p.size() / 2, p.end());
        out.median_position_m = p[p.size() / 2];
    }
    return out;
}

}  // namespace nbv::drivers
