#pragma once
// Texture at the camera's resolution (paper, section II.B, Fig. 5): instead of one colour per
// depth-image point, each triangle the camera saw whole gets texture coordinates, its corners
// projected into the picture taken with the image. How well the picture shows a triangle is its
// texel density: the picture's pixels per metre across the surface, fx * cos(angle) / depth.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "nbv/engine/acquisition/camera_model.hpp"
#include "nbv/engine/acquisition/colorize.hpp"
#include "nbv/engine/acquisition/scan_mesh.hpp"

namespace nbv {

struct CameraTexture {
    /// Per vertex: its pixel over the picture's size, (0, 0) the top-left corner of the top-left
    /// pixel and (1, 1) the bottom-right one's far corner. (0, 0) where the camera does not see it.
    std::vector<Eigen::Vector2f> uv;
    /// Per triangle: the pixels per metre the picture has across it (> 0 where the camera sees
    /// all three corners, in the picture and unoccluded, and its front; 0 where not textured).
    std::vector<float> density_px_per_m;

    bool textured(std::size_t triangle) const { return density_px_per_m[triangle] > 0.0f; }
    std::size_t textured_count() const;
};

/// The picture coordinates (CameraTexture::uv's convention) of a point in the camera's frame in
/// front of it; outside [0, 1] where it lies outside the picture.
inline Eigen::Vector2f picture_uv(const PinholeCamera& camera, const Eigen::Vector3f& p_camera) {
    const double u = camera.fx_px * p_camera.x() / p_camera.z() + camera.cx_px, v = camera.fy_px * p_camera.y() / p_camera.z() + camera.cy_px;
    return {static_cast<float>((u + 0.5) / camera.width_px), static_cast<float>((v + 0.5) / camera.height_px)};
}

/// The picture's coordinates of `mesh` (scanner frame) as seen by `camera` at T_scanner_camera,
/// with colorize()'s occlusion test.
CameraTexture camera_texture(const ScanMesh& mesh, const PinholeCamera& camera, const Eigen::Isometry3d& T_scanner_camera,
                             const ColorizeParams& params = {});

}  // namespace nbv
