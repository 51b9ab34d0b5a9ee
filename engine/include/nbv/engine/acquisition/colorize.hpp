#pragma once
// Texture from the camera (paper, section II.B, Fig. 5): every vertex the camera sees takes the
// color of its pixel through the calibration T_scanner_camera; vertices the camera does not see
// (outside its view, or hidden behind nearer surfaces from the camera's viewpoint) keep a grey
// value from their remission.
#include <Eigen/Geometry>
#include <vector>

#include "nbv/engine/acquisition/camera_model.hpp"
#include "nbv/engine/acquisition/scan_mesh.hpp"

namespace nbv {

struct ColorizeParams {
    double occlusion_tolerance_m = 0.03;        ///< behind the camera's nearest surface by more: hidden
    double occlusion_tolerance_per_m = 0.02;    ///< plus this much per metre of depth
};

/// Depth (camera z, m) of the nearest mesh surface per pixel; +inf where the mesh is absent.
std::vector<float> render_depth(const ScanMesh& mesh, const PinholeCamera& camera,
                                const Eigen::Isometry3d& T_camera_scanner);

/// Per vertex: true where the camera sees it (in the image and not occluded).
std::vector<std::uint8_t> camera_visibility(const ScanMesh& mesh, const PinholeCamera& camera,
                                            const Eigen::Isometry3d& T_scanner_camera,
                                            const ColorizeParams& params = {});

/// Sets mesh.colors and mesh.has_camera_color; `image` may be empty (all grey).
void colorize(ScanMesh& mesh, const RgbImage& image, const PinholeCamera& camera,
              const Eigen::Isometry3d& T_scanner_camera, const ColorizeParams& params = {});

/// The grey a vertex of this remission gets when no camera color is known.
inline Rgb8 remission_grey(float remission) {
    const float clamped = remission < 0.0f ? 0.0f : (remission > 1.0f ? 1.0f : remission);
    const auto g = static_cast<std::uint8_t>(clamped * 255.0f + 0.5f);
    return {g, g, g};
}

}  // namespace nbv
