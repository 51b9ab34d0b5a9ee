#pragma once
// A planar robot pose (x, y, yaw) on the floor plane, with the composition rules of SE(2).
#include <Eigen/Geometry>
#include <ostream>

#include "nbv/engine/math/angles.hpp"

namespace nbv {

struct Pose2 {
    double x_m = 0.0;
    double y_m = 0.0;
    double yaw_rad = 0.0;

    /// this * other: `other` expressed in this pose's frame, returned in the parent frame.
    Pose2 operator*(const Pose2& other) const {
        const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
        return {x_m + c * other.x_m - s * other.y_m, y_m + s * other.x_m + c * other.y_m,
                wrap_angle(yaw_rad + other.yaw_rad)};
    }
    Pose2 inverse() const {
        const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
        return {-(c * x_m + s * y_m), -(-s * x_m + c * y_m), wrap_angle(-yaw_rad)};
    }
    Eigen::Vector2d translation() const { return {x_m, y_m}; }
    /// The pose as a 3D rigid transform on the plane z = floor_z_m.
    Eigen::Isometry3d to_isometry(double floor_z_m = 0.0) const {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        T.translation() = Eigen::Vector3d(x_m, y_m, floor_z_m);
        return T;
    }
};

inline std::ostream& operator<<(std::ostream& os, const Pose2& p) {
    return os << "Pose2(x=" << p.x_m << " m, y=" << p.y_m << " m, yaw=" << rad_to_deg(p.yaw_rad)
              << " deg)";
}

}  // namespace nbv
