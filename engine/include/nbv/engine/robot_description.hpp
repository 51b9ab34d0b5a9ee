#pragma once
// What the engine knows about its own robot: where the scanner and camera sit, and the body the
// scanner sees. Robot frame: x forward, y left, z up, origin on the floor between the wheels.
// Scanner frame (rosi_geometry.hpp): z along the rotation axis (forward), x up, y right.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "nbv/engine/acquisition/camera_model.hpp"
#include "nbv/engine/math/angles.hpp"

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

/// The base's odometry noise, 1 sigma: what the robot's file declares, what the mission's
/// uncertainty model assumes and what the simulated base draws.
struct OdometryNoise {
    double distance_sigma_per_m = 0.02;                 ///< of the distance driven, per metre
    double heading_sigma_rad_per_m = deg_to_rad(1.0);   ///< heading drift over one straight move, per metre
    double turn_sigma_per_rad = 0.01;                   ///< of a turn, per radian turned
};

/// The robot: one struct for everything that simulates or plans (drivers/io/robot_files.hpp
/// reads it from a robot file, docs/ROBOT.md). The defaults are a common indoor research platform
/// 0.55 m across (assets/robots/research-0.55m.yaml) carrying the paper's RoSi scanner and camera;
/// the paper's own 0.8 m platform is assets/robots/rosete-0.8m.yaml.
struct RobotDescription {
    std::string name = "research-0.55m";
    /// The footprint: a circle of footprint_radius_m about the robot origin. A polygon (robot
    /// frame, counter-clockwise), where the file gives one, is planned as the circle around it
    /// (footprint_radius_m is then its farthest corner).
    std::vector<Eigen::Vector2d> footprint_polygon_m;
    /// The scanner 0.85 m above the floor, 0.15 m behind the axle centre, looking forward.
    Eigen::Isometry3d T_robot_scanner = default_scanner_mount();
    /// Boxes of the robot's body in the robot frame: the base and the mast under the scanner.
    std::vector<AxisBox> body_robot = {
        {{-0.19, -0.19, 0.05}, {0.19, 0.19, 0.40}},
        {{-0.20, -0.04, 0.40}, {-0.10, 0.04, 0.72}},
    };
    double footprint_radius_m = 0.275; ///< circle around the robot origin that holds the base
    double height_m = 1.05;            ///< everything higher than this is a high obstacle
    /// Lower points are floor: what the base rolls over (a threshold, a cable).
    double step_height_m = 0.06;
    double max_speed_mps = 1.0;
    double max_turn_rate_rad_s = deg_to_rad(90.0);
    OdometryNoise odometry{};
    double image_time_s = 10.0;        ///< one depth image (the RoSi turns half a revolution)
    PinholeCamera camera{};
    /// The camera 0.12 m above the scanner and 0.04 m to its right, looking forward.
    Eigen::Isometry3d T_scanner_camera = default_camera_mount();

    static Eigen::Isometry3d default_scanner_mount();
    static Eigen::Isometry3d default_camera_mount();
};

}  // namespace nbv
