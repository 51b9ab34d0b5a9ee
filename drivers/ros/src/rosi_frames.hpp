#pragma once
// The RoSi from tf (private to drivers/ros): where the scanner sits and how far the unit has
// turned, read from the laser frame's pose in the robot's frame (tf base_link -> the LaserScan's
// frame at a line's time), whatever joints and fixed frames lie between. A RoSi turns its scan
// plane about the line's middle beam (the laser frame's x, LaserScan angle 0): that beam is the
// axis. The engine's scanner frame (robot_description.hpp) has z along the axis, x up (the robot's
// up, made perpendicular to the axis) and y right, its origin the laser's; the unit's angle is
// 0 where the scan plane stands upright with its first value (LaserScan angle -90 deg) up. Pure:
// no ROS.
#include <Eigen/Geometry>
#include <optional>

namespace nbv::drivers {

/// The scanner frame in the robot's frame for the laser frame `T_base_laser`; nullopt where the
/// axis is within 25 deg of vertical (no "up" across it: not a RoSi on a robot).
std::optional<Eigen::Isometry3d> rosi_scanner_frame(const Eigen::Isometry3d& T_base_laser);

/// The unit's angle (rad, in (-pi, pi]) for the laser frame `T_base_laser` in scanner frame
/// `T_base_scanner`; nullopt where the laser's middle beam is more than `max_axis_error_rad` off
/// the scanner's axis (a tilting unit, or another scanner's frame).
std::optional<double> rosi_axis_angle(const Eigen::Isometry3d& T_base_scanner, const Eigen::Isometry3d& T_base_laser,
                                      double max_axis_error_rad = 0.035);

}  // namespace nbv::drivers
