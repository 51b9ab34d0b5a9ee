#pragma once
// The real RoSi in files: the robot file's `rosi:` section names its devices (the LMS200's and the
// rotation unit's serial lines, rates, variant, the unit's kind) and the calibration file that
// holds the scanner's mount on the unit, written by `station calibrate-rosi` (docs/ROBOT.md,
// docs/ACQUISITION.md). Both are refused naming the file and the key for anything malformed.
#include <filesystem>
#include <optional>
#include <string>

#include "nbv/drivers/lms/rosi_scanner.hpp"
#include "nbv/engine/acquisition/rosi_calibration.hpp"

namespace nbv::drivers {

struct RobotRosi {
    RosiScannerConfig scanner;  ///< with the calibration's mount where one is named and exists
    std::optional<std::filesystem::path> calibration_file;  ///< resolved against the robot file
    bool calibrated = false;    ///< the calibration file was there and read
};

/// The robot file's `rosi:` section; nullopt where the robot has none. Throws FileError.
std::optional<RobotRosi> read_robot_rosi(const std::filesystem::path& robot_file);
RobotRosi parse_robot_rosi(const std::string& text, const std::filesystem::path& robot_file);

/// A calibration file's mount. Throws FileError.
RosiMount read_rosi_calibration(const std::filesystem::path& path);
/// The file for a calibration (what read_rosi_calibration reads back), with its figures as comments.
std::string rosi_calibration_text(const RosiCalibration& calibration);

}  // namespace nbv::drivers
