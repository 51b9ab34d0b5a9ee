#pragma once
// Camera-to-scanner calibration as in the paper (section II.B): from a rough guess, the extrinsic
// T_scanner_camera is refined until the scanner's remission, projected into the camera, correlates
// best with the image intensity. The measure is the normalised cross-correlation (NCC) over all
// visible points of all views; it is maximised by Nelder-Mead over the six pose parameters, on
// successively less blurred images so that a guess several pixels off still finds the peak.
//
// Its uncertainty comes from the peak's shape: the NCC's Hessian H over the six parameters at
// the result (central differences on the unblurred images) and the NCC's own standard error,
// (1 - r^2) / sqrt(n - 1) for n points (Fisher; the points are taken as independent, which
// neighbouring pixels are not, so it is a lower bound). A parameter change that lowers the NCC by
// one standard error is one sigma: the covariance is 2 se (-H)^-1. A direction the peak does not
// curve in (a plain wall: no texture to correlate) has no finite sigma: the result does not
// constrain the mount there.
#include <Eigen/Geometry>
#include <limits>
#include <vector>

#include "nbv/engine/acquisition/camera_model.hpp"
#include "nbv/engine/acquisition/scan_mesh.hpp"

namespace nbv {

/// One calibration view: a triangulated depth image (scanner frame, with remission) and the
/// camera image taken from the same place.
struct CalibrationView {
    ScanMesh mesh;
    GrayImage image;
};

struct CameraCalibrationParams {
    std::vector<double> blur_sigmas_px = {4.0, 2.0, 1.0, 0.0};  ///< coarse to fine, 0 = none
    double initial_step_m = 0.02;                ///< first simplex size, translation
    double initial_step_rad = 0.0175;            ///< first simplex size, rotation (1 deg)
    int max_evaluations_per_level = 1500;
    double ncc_tolerance = 1e-7;
};

struct CameraCalibrationResult {
    Eigen::Isometry3d T_scanner_camera = Eigen::Isometry3d::Identity();
    double ncc_initial = 0.0;
    double ncc_final = 0.0;
    int evaluations = 0;
    int points_used = 0;
    bool converged = false;
    /// One sigma of the translation (m, scanner frame) then the rotation vector (rad) applied to
    /// the result; infinite where the peak does not curve.
    Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Constant(std::numeric_limits<double>::infinity());
    /// The least certain direction (unit, rotations as displacements at 1 m) and its sigma there.
    Eigen::Matrix<double, 6, 1> weakest_direction = Eigen::Matrix<double, 6, 1>::Zero();
    double weakest_sigma = std::numeric_limits<double>::infinity();
};

/// The result constrains the mount: every direction's sigma within `max_sigma` (m, rotations at
/// 1 m: 0.01 is 1 cm or 0.57 deg).
inline bool constrained(const CameraCalibrationResult& r, double max_sigma = 0.01) { return r.weakest_sigma <= max_sigma; }

/// NCC between remission and image intensity of the points visible under T_scanner_camera.
double remission_intensity_ncc(const std::vector<CalibrationView>& views,
                               const PinholeCamera& camera,
                               const Eigen::Isometry3d& T_scanner_camera, int* points_used = nullptr);

CameraCalibrationResult calibrate_camera(const std::vector<CalibrationView>& views,
                                         const PinholeCamera& camera,
                                         const Eigen::Isometry3d& T_scanner_camera_guess,
                                         const CameraCalibrationParams& params = {});

/// Separable Gaussian blur; sigma 0 returns the image unchanged.
GrayImage gaussian_blur(const GrayImage& image, double sigma_px);

}  // namespace nbv
