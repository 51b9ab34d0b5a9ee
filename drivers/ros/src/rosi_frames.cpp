#include "rosi_frames.hpp"

#include <algorithm>
#include <cmath>

namespace nbv::drivers {

std::optional<Eigen::Isometry3d> rosi_scanner_frame(const Eigen::Isometry3d& T_base_laser) {
    const Eigen::Vector3d axis = T_base_laser.linear().col(0).normalized();
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ() - axis.z() * axis;  // the robot's up across the axis
    if (up.norm() < std::sin(25.0 * M_PI / 180.0)) return std::nullopt;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear().col(0) = up.normalized();
    T.linear().col(2) = axis;
    T.linear().col(1) = axis.cross(T.linear().col(0));
    T.translation() = T_base_laser.translation();
    return T;
}

std::optional<double> rosi_axis_angle(const Eigen::Isometry3d& T_base_scanner, const Eigen::Isometry3d& T_base_laser,
                                      double max_axis_error_rad) {
    // The laser's axes in the scanner frame: its x (the middle beam) along z; its -y (the first
    // value's direction) at the unit's angle from x about z.
    const Eigen::Matrix3d R = T_base_scanner.linear().transpose() * T_base_laser.linear();
    const Eigen::Vector3d beam = R.col(0), first = -R.col(1);
    if (std::acos(std::clamp(beam.z() / beam.norm(), -1.0, 1.0)) > max_axis_error_rad) return std::nullopt;
    return std::atan2(first.y(), first.x());
}

}  // namespace nbv::drivers
