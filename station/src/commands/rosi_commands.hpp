#pragma once
// The real RoSi from the station: `station calibrate-rosi` (the mount from a full turn of a room
// corner) and the device image `station scan --devices` takes (docs/ACQUISITION.md).
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "nbv/engine/sensors.hpp"

namespace nbv::station {

void register_calibrate_rosi_command(CLI::App& app, std::function<int()>& run);

/// One depth image from the robot file's RoSi devices (its rosi: section and calibration).
/// InputError for a robot file without the section or a port that cannot be opened.
Acquisition take_device_image(const std::string& robot_file);

}  // namespace nbv::station
