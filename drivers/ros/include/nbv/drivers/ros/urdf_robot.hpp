#pragma once
// The robot's body from its URDF, as ROS robots carry it (the `robot_description` parameter that
// robot_state_publisher reads), and a URDF of a RobotDescription for the simulated ROS robot.
// The body is the URDF's collision geometry (boxes, cylinders, spheres; meshes are named, not
// counted), each element in the robot's frame with every joint at zero. From it: the footprint,
// the convex hull of the elements seen from above (a round one's circle at 32 points); the
// height, their highest point (the scanner's origin at least); and the body the scanner sees,
// the elements' bounding boxes that do not hold the scanner's own origin (a unit's housing, or
// the robot's whole outline, cannot be measured from inside it). Speeds, odometry noise and the camera stay the
// robot file's (a URDF holds none of them); the mounts come from tf.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "nbv/engine/robot_description.hpp"

namespace nbv::drivers {

struct UrdfBody {
    std::string name;                       ///< the URDF's robot name
    std::vector<AxisBox> collisions_robot;  ///< each collision element's bounding box in the robot frame
    std::vector<Eigen::Vector2d> outline_robot;  ///< their outlines from above (corners, circles' points)
    std::vector<std::string> mesh_links;    ///< links with mesh collisions, not counted
};

/// The collision boxes of `urdf_xml` in `base_frame` (a link of it: the robot frame, on the floor).
/// std::invalid_argument naming what is wrong: not a URDF, no link `base_frame`, no collision
/// geometry that could be counted.
UrdfBody read_urdf_body(const std::string& urdf_xml, const std::string& base_frame);

/// `robot` with `body`'s name, footprint (polygon and radius), height and seen body, the scanner at
/// robot.T_robot_scanner. std::invalid_argument where the footprint reaches less than 0.1 m from
/// the origin or lies beside it (the origin is between the wheels).
void apply_urdf_body(const UrdfBody& body, RobotDescription& robot);

/// The frames robot_urdf names (those the simulated ROS robot publishes on tf).
struct RobotUrdfFrames {
    std::string base = "base_link";
    std::string rosi_base = "rosi_base";  ///< the unit on the base: the engine's scanner frame
    std::string rosi_link = "rosi_link";  ///< the unit's turning frame
    std::string rosi_joint = "rosi_joint";
    std::string laser = "laser";
    std::string camera = "camera";
};

/// `robot` as a URDF: its body boxes and its outline (the footprint's circle from the floor to
/// its height, as it plans and collides) as base's collisions, and the frames: rosi_base at the
/// scanner's mount, the joint turning rosi_link about `joint_axis` (continuous; revolute within
/// +-joint_limit_rad where that is > 0, a tilting unit's), the laser on it at `T_link_laser`, the
/// camera on rosi_base. read_urdf_body + apply_urdf_body give back its body,
/// height and footprint radius (the footprint as a 32-gon in that circle).
std::string robot_urdf(const RobotDescription& robot, const RobotUrdfFrames& frames, const Eigen::Isometry3d& T_link_laser,
                       const Eigen::Vector3d& joint_axis = Eigen::Vector3d::UnitZ(), double joint_limit_rad = 0.0);

}  // namespace nbv::drivers
