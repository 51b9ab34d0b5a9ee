#include "rosi_frames.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/QR>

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

std::optional<UnitMotion> unit_motion(const Eigen::Isometry3d& T_base_laser_a, const Eigen::Isometry3d& T_base_laser_b) {
    const Eigen::AngleAxisd turn(T_base_laser_b.linear() * T_base_laser_a.linear().transpose());  // in the robot frame
    if (!(turn.angle() > M_PI / 180.0)) return std::nullopt;
    UnitMotion m;
    m.axis = turn.axis().normalized(), m.angle_rad = turn.angle();
    // The laser's origin turns about the axis through c: p_b - c = R (p_a - c), so (I - R) c = p_b - R p_a
    // (c along the axis is free: the least-squares answer, then moved to the point nearest p_a).
    const Eigen::Matrix3d R = turn.toRotationMatrix();
    const Eigen::Vector3d p_a = T_base_laser_a.translation(), p_b = T_base_laser_b.translation();
    const Eigen::Vector3d c = (Eigen::Matrix3d::Identity() - R).completeOrthogonalDecomposition().solve(p_b - R * p_a);
    m.axis_point = c + (p_a - c).dot(m.axis) * m.axis;
    const Eigen::Vector3d beam = T_base_laser_a.linear().col(0).normalized();
    m.about_beam = std::abs(m.axis.dot(beam)) > std::cos(25.0 * M_PI / 180.0);
    return m;
}

std::optional<Eigen::Isometry3d> tilt_scanner_frame(const UnitMotion& m, const Eigen::Isometry3d& T_base_laser) {
    const Eigen::Vector3d& axis = m.axis;
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ(), beam = T_base_laser.linear().col(0);
    Eigen::Vector3d forward = up.cross(axis);
    if (forward.norm() < std::sin(25.0 * M_PI / 180.0)) {
        forward = beam - beam.z() * up;  // an upright axis: the beam's own heading
        if (forward.norm() < std::sin(25.0 * M_PI / 180.0)) return std::nullopt;
    } else if (forward.dot(beam) < 0) {
        forward = -forward;
    }
    forward.z() = 0.0;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear().col(2) = forward.normalized();
    T.linear().col(0) = up;
    T.linear().col(1) = T.linear().col(2).cross(up);
    T.translation() = m.axis_point;
    return T;
}

}  // namespace nbv::drivers
