#pragma once
// The simulator's own collision model: everything of the world between a low step height and the
// robot's height, rasterised onto a fine 2D grid, with the distance to the nearest obstacle per
// cell. Only the simulated base uses it; the engine builds its own map from sensor data.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "nbv/drivers/world/world_mesh.hpp"

namespace nbv::drivers {

struct ObstacleMapParams {
    double cell_m = 0.02;
    double step_height_m = 0.03;  ///< lower things (the floor) do not block the base
};

class ObstacleMap {
public:
    /// Obstacles are the parts of `world` between floor + step height and floor + height_m.
    ObstacleMap(const WorldMesh& world, double height_m, const ObstacleMapParams& params = {});

    /// Distance (m) from p's cell to the nearest obstacle (the distance transform's value for
    /// the cell's centre, within 1.5 cm of p's own); 0 outside the world's bounds.
    double clearance_m(const Eigen::Vector2d& p) const;
    /// The same, measured from p itself within 0.6 m of an obstacle: what the base's collision
    /// test uses, so that a motion away from an obstacle never comes closer to it (read from the
    /// cell, a 1 cm step away from a jamb was now and then blocked by it).
    double exact_clearance_m(const Eigen::Vector2d& p) const;
    bool inside(const Eigen::Vector2d& p) const;
    /// The centre of the obstacle cell nearest to p within `within_m` (what a bumper ring
    /// touches first), or nullopt where there is none.
    std::optional<Eigen::Vector2d> nearest_obstacle(const Eigen::Vector2d& p, double within_m) const;
    const cv::Mat& occupied() const { return occupied_; }  ///< CV_8U, 255 = obstacle

private:
    Eigen::Vector2d origin_;
    double cell_m_;
    cv::Mat occupied_;
    cv::Mat clearance_cells_;  ///< CV_32F
};

}  // namespace nbv::drivers
