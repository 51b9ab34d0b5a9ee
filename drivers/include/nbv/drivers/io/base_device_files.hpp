#pragma once
// The robot file's `base_device:` section (docs/ROBOT.md): the serial line of a base that speaks
// docs/BASE_PROTOCOL.md (LineBase), its rate and how long past a motion's expected time an answer
// may take. The speeds a motion's wait is judged by are the robot's own (its `base:` section).
// Refused naming the file and the key.
#include <filesystem>
#include <optional>
#include <string>

#include "nbv/drivers/base/line_base.hpp"
#include "nbv/engine/robot_description.hpp"

namespace nbv::drivers {

struct RobotBaseDevice {
    std::string port;       ///< the base's serial line (/dev/ttyUSB0)
    int baud = 115200;
    double answer_margin_s = 2.0;
};

/// nullopt where the robot file has no base_device section. Throws FileError.
std::optional<RobotBaseDevice> read_robot_base_device(const std::filesystem::path& robot_file);

/// The LineBase for that device on `robot`, its odometry's origin at `start` in the map.
LineBaseConfig line_base_config(const RobotBaseDevice& device, const RobotDescription& robot, const Pose2& start);

}  // namespace nbv::drivers
