#pragma once
// Between the engine's planar angles and ROS 1's quaternions (REP 103: z up), for the bridge's files.
#include <geometry_msgs/Quaternion.h>

#include <cmath>

namespace nbv::drivers {

/// The rotation by `yaw_rad` about z.
inline geometry_msgs::Quaternion yaw_quaternion(double yaw_rad) {
    geometry_msgs::Quaternion q;
    q.z = std::sin(0.5 * yaw_rad), q.w = std::cos(0.5 * yaw_rad);
    return q;
}

/// The heading of a rotation (its yaw about z).
inline double yaw_of(const geometry_msgs::Quaternion& q) {
    return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

}  // namespace nbv::drivers
