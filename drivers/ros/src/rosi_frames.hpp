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

/// How a unit turns its scan plane, from the laser frame at two times: about `axis` (unit, in the
/// robot's frame) by `angle_rad` (> 0) between them. A RoSi's axis is the middle beam.
struct UnitMotion {
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();  ///< the point on the axis nearest the laser's origin
    double angle_rad = 0.0;
    bool about_beam = false;  ///< the axis within 25 deg of the laser's x: a RoSi
};

/// nullopt where the laser turned less than 1 deg from `T_a` to `T_b` (no axis to tell).
std::optional<UnitMotion> unit_motion(const Eigen::Isometry3d& T_base_laser_a, const Eigen::Isometry3d& T_base_laser_b);

/// A tilting unit's scanner frame (its scan plane turned about `m.axis`, not the middle beam): its
/// origin the point on the axis nearest the laser's (the same whenever it is measured), z level
/// and forward (across a level axis on the beam's side, as a nodding unit looks; along the beam
/// at `T_base_laser` made level where the axis stands upright, as a spinning one), x up. nullopt
/// where the beam stands within 25 deg of vertical about an upright axis.
std::optional<Eigen::Isometry3d> tilt_scanner_frame(const UnitMotion& m, const Eigen::Isometry3d& T_base_laser);

}  // namespace nbv::drivers
