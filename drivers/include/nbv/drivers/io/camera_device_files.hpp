#pragma once
// The robot file's `camera_device:` section (docs/ROBOT.md): the real camera's source (a V4L2
// device or a recorded image sequence) and its intrinsics file (OpenCV YAML, written by
// `station calibrate-intrinsics`), relative to the robot file. Refused naming the file and key.
#include <filesystem>
#include <optional>
#include <string>

#include "nbv/drivers/camera/camera_intrinsics.hpp"

namespace nbv::drivers {

struct RobotCameraDevice {
    std::string source;                     ///< /dev/video0, its number, or frames/%04d.png
    std::filesystem::path intrinsics_file;  ///< resolved against the robot file
    CameraIntrinsics intrinsics;
};

/// nullopt where the robot file has no camera_device section. Throws FileError.
std::optional<RobotCameraDevice> read_robot_camera_device(const std::filesystem::path& robot_file);

}  // namespace nbv::drivers
