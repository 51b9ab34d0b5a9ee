#include "nbv/engine/planning/map_grid.hpp"

namespace nbv {

MapGrid::Update MapGrid::update(const ScanMap& map) {
    if (map.revision() == revision_) return Update::UpToDate;
    bool moved = map.size() < poses_.size();
    for (std::size_t i = 0; !moved && i < poses_.size(); ++i) {
        moved = map.scan(static_cast<int>(i)).T_map_scan.matrix() != poses_[i].matrix();
    }
    const std::size_t first = moved ? 0 : poses_.size();
    if (moved) {
        grid_.clear();
        poses_.clear();
    }
    for (std::size_t i = first; i < map.size(); ++i) {
        const MappedScan& s = map.scan(static_cast<int>(i));
        poses_.push_back(s.T_map_scan);
        // An image whose registration failed may sit anywhere its odometry guess put it: it would
        // draw walls where there are none. It stays out of the grid.
        if (!s.registered && i > 0) continue;
        grid_.add_image(s.cloud.points, s.T_map_scan);
        const Eigen::Vector3d robot = (s.T_map_scan * T_scan_robot_).translation();
        grid_.mark_driven(robot.head<2>(), grid_.config().robot_radius_m);
    }
    if (first == 0) {
        for (const auto& [a, b] : driven_) grid_.mark_driven_segment(a, b, grid_.config().robot_radius_m);
        for (const Eigen::Vector2d& xy : bumps_) grid_.mark_bump(xy);
    }
    grid_.update_indirect();
    revision_ = map.revision();
    return moved ? Update::Rebuilt : Update::Incremental;
}

void MapGrid::restore(std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> driven, std::vector<Eigen::Vector2d> bumps) {
    driven_ = std::move(driven);
    bumps_ = std::move(bumps);
    grid_.clear();
    poses_.clear();
    revision_ = ~std::uint64_t{0};
}

void MapGrid::add_driven_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    driven_.emplace_back(a, b);
    grid_.mark_driven_segment(a, b, grid_.config().robot_radius_m);
    grid_.update_indirect();
}

void MapGrid::add_bump(const Eigen::Vector2d& xy) {
    bumps_.push_back(xy);
    grid_.mark_bump(xy);
    grid_.update_indirect();
}

}  // namespace nbv
