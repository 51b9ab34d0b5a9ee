#pragma once
// `station replay BAG --format rosbag`: the depth images of a ROS bag (drivers/ros/session_bag.hpp)
// through the acquisition pipeline, with the odometry as their initial poses, for replay's
// registration (replay_command.cpp).
#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "nbv/engine/acquisition/scan_mesh.hpp"
#include "nbv/engine/registration/surfel_cloud.hpp"

namespace nbv::station {

/// What a replay registers: one cloud per scan, its name and initial pose (where known); the
/// meshes where the scans were assembled here (a bag's), to be written with the session.
struct ReplayInput {
    std::vector<std::string> names;
    std::vector<SurfelCloud> clouds;
    std::vector<std::optional<Eigen::Isometry3d>> initial;
    std::vector<ScanMesh> meshes;
};

/// The bag's topics and the RoSi joint's name.
struct BagReplayOptions {
    std::string scan_topic = "scan", joint_topic = "joint_states", joint_name = "rosi_joint", odom_topic = "odom";
    std::string images_topic = "nbv/images";
    std::string rosi_angle = "joint_states";  ///< or tf: the unit's turn and the mounts from /tf and /tf_static
    std::string cloud_topic;                  ///< not empty: the images from the sweeps there instead of lines
    std::string base_frame = "base_link";
    std::string camera_raw_topic;             ///< not empty: the camera's raw pictures there, undistorted
};
void add_bag_replay_options(CLI::App& command, BagReplayOptions& options);

/// The images of `bag` for the robot of `robot_file` (empty: the default robot). InputError
/// naming the bag and why where it cannot be read or holds no image; also where the station was
/// built without ROS 1.
ReplayInput load_bag(const std::string& bag, const BagReplayOptions& options, const std::string& robot_file);

}  // namespace nbv::station
