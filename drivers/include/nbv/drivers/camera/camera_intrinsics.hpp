#pragma once
// A real camera's intrinsics: the pinhole the engine projects with and the lens distortion that
// the driver removes from every image before the engine sees it (engine images are ideal pinhole
// images). Files in OpenCV's calibration YAML (image_width, image_height, camera_matrix,
// distortion_coefficients: k1 k2 p1 p2 [k3]); a chessboard calibration that writes them.
#include <filesystem>
#include <string>
#include <vector>

#include "nbv/engine/acquisition/camera_model.hpp"

namespace nbv::drivers {

struct CameraIntrinsics {
    PinholeCamera pinhole;
    std::vector<double> distortion;  ///< OpenCV's k1 k2 p1 p2 k3 (empty: none)
};

/// Throws FileError naming the file and the missing or malformed entry.
CameraIntrinsics read_camera_intrinsics(const std::filesystem::path& path);
/// Written whole (through a neighbouring file); `rms_px` kept as the calibration's figure.
void write_camera_intrinsics(const std::filesystem::path& path, const CameraIntrinsics& intrinsics, double rms_px);

struct ChessboardCalibration {
    CameraIntrinsics intrinsics;
    double rms_px = 0.0;                ///< the corners' reprojection error
    int images_used = 0;
    std::vector<std::string> refused;   ///< images where no board was found, by name
};

/// OpenCV's chessboard calibration over `images` (PNG or JPEG) of a board with `columns` x `rows`
/// inner corners `square_m` apart. Throws FileError for an unreadable image or images of
/// different sizes, std::invalid_argument for a bad board or fewer than three boards found.
ChessboardCalibration calibrate_chessboard(const std::vector<std::filesystem::path>& images, int columns, int rows,
                                           double square_m);

}  // namespace nbv::drivers
