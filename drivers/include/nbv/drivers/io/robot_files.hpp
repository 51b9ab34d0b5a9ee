#pragma once
// Robot files (docs/ROBOT.md): the robot's footprint, height, step height, body, scanner and
// camera mounts, camera intrinsics, speed limits, odometry noise and image time, in the YAML
// subset of yaml_subset.hpp. Every key is optional (the default robot's value); an unknown key,
// a value of the wrong type or out of its range is refused naming the file, the key and why.
#include <filesystem>
#include <string>

#include "nbv/engine/robot_description.hpp"

namespace nbv::drivers {

/// Throws FileError naming the file and the key for anything malformed or out of range.
RobotDescription read_robot_file(const std::filesystem::path& path);
RobotDescription parse_robot_file(const std::string& text, const std::filesystem::path& path);

/// A session's robot: the folder's robot.yaml, or the default robot where it has none (sessions
/// older than robot files). Throws FileError for a malformed robot.yaml.
RobotDescription read_session_robot(const std::filesystem::path& session);

/// The robot as a file that read_robot_file reads back to the same values (a session's
/// robot.yaml).
std::string robot_file_text(const RobotDescription& robot);

}  // namespace nbv::drivers
