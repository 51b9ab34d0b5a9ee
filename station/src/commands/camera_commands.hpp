#pragma once
// The camera's calibrations from the station: `station calibrate-intrinsics` (OpenCV's chessboard
// calibration over images of a board) and `station calibrate` (the camera's mount on the scanner
// by the paper's remission / intensity correlation, on recorded scan and image pairs).
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

void register_camera_commands(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
