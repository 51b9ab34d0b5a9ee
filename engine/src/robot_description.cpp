#include "nbv/engine/robot_description.hpp"

namespace nbv {

Eigen::Matrix3d scanner_axes_in_robot() {
    Eigen::Matrix3d R;
    R.col(0) = Eigen::Vector3d::UnitZ();   // x_s: up
    R.col(1) = -Eigen::Vector3d::UnitY();  // y_s: right
    R.col(2) = Eigen::Vector3d::UnitX();   // z_s: forward
    return R;
}

Eigen::Matrix3d camera_axes_in_scanner() {
    Eigen::Matrix3d R;
    R.col(0) = Eigen::Vector3d::UnitY();   // x_c: right
    R.col(1) = -Eigen::Vector3d::UnitX();  // y_c: down
    R.col(2) = Eigen::Vector3d::UnitZ();   // z_c: forward
    return R;
}

Eigen::Isometry3d RobotDescription::default_scanner_mount() {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = scanner_axes_in_robot();
    T.translation() = Eigen::Vector3d(-0.15, 0.0, 0.85);
    return T;
}

Eigen::Isometry3d RobotDescription::default_camera_mount() {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = camera_axes_in_scanner();
    T.translation() = Eigen::Vector3d(0.12, 0.04, 0.02);  // scanner frame: up, right, forward
    return T;
}

}  // namespace nbv
