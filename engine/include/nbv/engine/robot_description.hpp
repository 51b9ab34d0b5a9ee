#pragma once
// What the engine knows about its own robot: where the scanner and camera sit, and the body the
// scanner sees. Robot frame: x forward, y left, z up, origin on the floor between the wheels.
// Scanner frame (rosi_geometry.hpp): z along the rotation axis (forward), x up, y right.
#include <Eigen/Geometry>
#include <vector>

#include "nbv/engine/acquisition/camera_model.hpp"

namespace nbv {

struct AxisBox {
    Eigen::Vector3d min = Eigen::Vector3d::Zero();
    Eigen::Vector3d max = Eigen::Vector3d::Zero();
    bool contains(const Eigen::Vector3d& p, double margin_m = 0.0) const {
        return (p.array() >= min.array() - margin_m).all() &&
               (p.array() <= max.array() + margin_m).all();
    }
};

/// Scanner axes in the robot frame: z_s = forward, x_s = up, y_s = right.
Eigen::Matrix3d scanner_axes_in_robot();
/// Camera (OpenCV axes) in the scanner frame: x_c = y_s (right), y_c = -x_s (down), z_c = z_s.
Eigen::Matrix3d camera_axes_in_scanner();

struct RobotDescription {
    /// The scanner 0.85 m above the floor, 0.15 m behind the axle centre, looking forward.
    Eigen::Isometry3d T_robot_scanner = default_scanner_mount();
    /// Boxes of the robot's body in the robot frame: the base and the mast under the scanner.
    std::vector<AxisBox> body_robot = {
        {{-0.30, -0.25, 0.05}, {0.30, 0.25, 0.45}},
        {{-0.20, -0.04, 0.45}, {-0.10, 0.04, 0.72}},
    };
    double footprint_radius_m = 0.40;  ///< circle around the robot origin that holds the base
    double height_m = 1.05;            ///< everything higher than this is a high obstacle
    PinholeCamera camera{};
    /// The camera 0.12 m above the scanner and 0.04 m to its right, looking forward.
    Eigen::Isometry3d T_scanner_camera = default_camera_mount();

    static Eigen::Isometry3d default_scanner_mount();
    static Eigen::Isometry3d default_camera_mount();
};

}  // namespace nbv
