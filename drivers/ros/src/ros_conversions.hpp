#pragma once
// Between the engine's poses and ROS 1's (REP 103: z up), for the bridge's files: planar angles
// and quaternions, isometries and tf transforms, and a transform looked up in a tf buffer.
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/TransformStamped.h>
#include <tf2/buffer_core.h>

#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <string>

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

/// A tf transform as an isometry.
inline Eigen::Isometry3d isometry_of(const geometry_msgs::Transform& t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
    return T;
}

/// `T` (child in parent) as a stamped tf transform.
inline geometry_msgs::TransformStamped transform_message(const Eigen::Isometry3d& T, const std::string& parent,
                                                         const std::string& child, const ros::Time& t) {
    geometry_msgs::TransformStamped m;
    m.header.stamp = t, m.header.frame_id = parent, m.child_frame_id = child;
    m.transform.translation.x = T.translation().x(), m.transform.translation.y = T.translation().y();
    m.transform.translation.z = T.translation().z();
    const Eigen::Quaterniond q(T.linear());
    m.transform.rotation.x = q.x(), m.transform.rotation.y = q.y(), m.transform.rotation.z = q.z(), m.transform.rotation.w = q.w();
    return m;
}

/// `frame`'s pose in `target` at `t` (ros::Time(0): the latest) where `tf` has it; else nullopt,
/// with tf's words in `why` where given.
inline std::optional<Eigen::Isometry3d> transform_at(const tf2::BufferCore& tf, const std::string& target, const std::string& frame,
                                                     const ros::Time& t, std::string* why = nullptr) {
    if (!tf.canTransform(target, frame, t, why)) return std::nullopt;
    return isometry_of(tf.lookupTransform(target, frame, t).transform);
}

}  // namespace nbv::drivers
