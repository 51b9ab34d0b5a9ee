#pragma once
// The real RoSi from the station: `station calibrate-rosi` (the mount from a full turn of a room
// corner) and the device image `station scan --devices` takes (docs/ACQUISITION.md).
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

#include "nbv/engine/sensors.hpp"

namespace nbv::station {

void register_calibrate_rosi_command(CLI::App& app, std::function<int()>& run);

/// One depth image from the robot file's RoSi devices (its rosi: section and calibration), and
/// the camera's image after it where the robot file names a camera_device (empty otherwise).
/// InputError for a robot file without the section or a device that cannot be opened.
struct DeviceImages {
    Acquisition depth;
    RgbImage camera;
    std::optional<PinholeCamera> camera_intrinsics;  ///< the camera device's, where there is one
};
DeviceImages take_device_images(const std::string& robot_file);
/// Whether the robot file names a camera_device (InputError for a malformed one).
bool robot_has_camera_device(const std::string& robot_file);

}  // namespace nbv::station
