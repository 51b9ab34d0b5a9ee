#pragma once
// Each image's estimated pose against the simulator's truth (a session's truth.json: the true
// robot pose at each image), for evaluation tools only.
//
//   {"format": "nbv-simulator-truth", "version": 1,
//    "images": [{"name": "scan000", "x": 4.6, "y": 4.0, "yaw_deg": 0.0}, ...]}
//
// The estimated robot pose of an image is its T_map_scan times the scanner mount's inverse; the
// error is planar (the robot's position and heading on the floor), the map frame being the world's.
#include <filesystem>
#include <string>
#include <vector>

#include "nbv/drivers/io/session_files.hpp"
#include "nbv/engine/math/pose2.hpp"

namespace nbv::drivers {

struct TruthPose {
    std::string name;
    Pose2 pose;  ///< the robot's true pose when the image was taken
};

/// Throws FileError naming the file for anything malformed.
std::vector<TruthPose> read_truth_json(const std::filesystem::path& path);

/// The images taken where the robot stood still (a stop): consecutive images whose true
/// positions lie within `within_m` of the one before, as the first and last image's index in
/// `truth`. The suite's stop count and `station gains`' stops are these.
struct Stop {
    std::size_t first = 0, last = 0;
};
std::vector<Stop> stops_of(const std::vector<TruthPose>& truth, double within_m = 0.05);

struct ImagePoseError {
    std::string name;
    double position_m = 0.0;
    double heading_rad = 0.0;  ///< absolute
    bool registered = true;    ///< false: the image holds its odometry guess, out of the model
};

struct PoseErrors {
    std::vector<ImagePoseError> images;  ///< in the session's order; images without truth left out
    double max_position_m = 0.0, median_position_m = 0.0, max_heading_rad = 0.0;
    std::string worst;  ///< the image with the largest position error
    /// The largest position error among the registered images (the model's).
    double model_max_position_m = 0.0;
};

PoseErrors pose_errors(const std::vector<SessionPose>& estimated, const std::vector<TruthPose>& truth,
                       const Eigen::Isometry3d& T_robot_scanner);

}  // namespace nbv::drivers
