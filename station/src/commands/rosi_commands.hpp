#pragma once
// The real RoSi from the station: `station calibrate-rosi` (the mount from a full turn of a room
// corner) and the device image `station scan --devices` takes (docs/ACQUISITION.md).
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

#include "nbv/drivers/camera/video_camera.hpp"
#include "nbv/drivers/io/camera_device_files.hpp"
#include "nbv/drivers/io/rosi_files.hpp"
#include "nbv/engine/sensors.hpp"

namespace nbv::station {

void register_calibrate_rosi_command(CLI::App& app, std::function<int()>& run);

/// The robot file's rosi: section, its calibration read (InputError naming the file where the
/// file names none, the section is missing or malformed).
drivers::RobotRosi robot_rosi(const std::string& robot_file);
/// The RoSi on those devices (InputError naming a port that cannot be opened) ...
std::unique_ptr<drivers::RosiScanner> open_scanner(const drivers::RobotRosi& rosi);
/// ... for images: with a warning where no calibration was read (the mount taken as ideal).
std::unique_ptr<drivers::RosiScanner> open_image_scanner(const drivers::RobotRosi& rosi);

/// The robot file's camera_device and the camera on it; both empty where it names none
/// (InputError for a malformed section or a camera that cannot be opened).
struct OpenedCamera {
    std::optional<drivers::RobotCameraDevice> device;
    std::unique_ptr<drivers::VideoCamera> camera;
};
OpenedCamera open_camera_device(const std::string& robot_file);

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
