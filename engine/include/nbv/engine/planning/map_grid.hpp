#pragma once
// Keeps an attributed grid in step with a ScanMap: images added since the last update are
// projected incrementally; when any earlier image's pose changed (loop closing), the grid is
// rebuilt from all images at their new poses. Where the robot stood for an image, the disc of its
// footprint is driven-over free floor (GridCell::driven).
#include <cstdint>
#include <vector>

#include "nbv/engine/planning/attributed_grid.hpp"
#include "nbv/engine/registration/scan_map.hpp"

namespace nbv {

class MapGrid {
public:
    /// T_scan_robot: the robot's origin in the scanner frame (T_robot_scanner's inverse), to
    /// find where the robot stood for each image.
    explicit MapGrid(GridConfig config = {},
                     const Eigen::Isometry3d& T_scan_robot = Eigen::Isometry3d::Identity())
        : grid_(config), T_scan_robot_(T_scan_robot) {}

    enum class Update { UpToDate, Incremental, Rebuilt };
    /// Brings the grid up to date with `map` (indirect attributes included).
    Update update(const ScanMap& map);

    /// The robot drove from a to b (map frame): its footprint swept free floor. Kept, and marked
    /// again after a rebuild; the indirect attributes are brought up to date.
    void add_driven_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b);

    /// The base sensed a low obstacle at xy (map frame) that stopped it (AttributedGrid::mark_bump).
    /// Kept, and marked again after a rebuild; the indirect attributes are brought up to date.
    void add_bump(const Eigen::Vector2d& xy);

    const AttributedGrid& grid() const { return grid_; }
    const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& driven_segments() const { return driven_; }
    const std::vector<Eigen::Vector2d>& bumps() const { return bumps_; }
    /// Starts again from the drives and bumps a checkpoint kept: the next update() builds the
    /// grid from the map's images and these.
    void restore(std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> driven, std::vector<Eigen::Vector2d> bumps);

private:
    AttributedGrid grid_;
    Eigen::Isometry3d T_scan_robot_;
    std::uint64_t revision_ = ~std::uint64_t{0};
    std::vector<Eigen::Isometry3d> poses_;  ///< of the images in the grid
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> driven_;
    std::vector<Eigen::Vector2d> bumps_;
};

}  // namespace nbv
