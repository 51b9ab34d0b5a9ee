#include "nbv/engine/acquisition/camera_texture.hpp"

#include <algorithm>
#include <cmath>

namespace nbv {

std::size_t CameraTexture::textured_count() const {
    return static_cast<std::size_t>(std::count_if(density_px_per_m.begin(), density_px_per_m.end(), [](float d) { return d > 0.0f; }));
}

CameraTexture camera_texture(const ScanMesh& mesh, const PinholeCamera& camera, const Eigen::Isometry3d& T_scanner_camera,
                             const ColorizeParams& params) {
    CameraTexture out;
    out.uv.assign(mesh.size(), Eigen::Vector2f::Zero());
    out.density_px_per_m.assign(mesh.triangles.size(), 0.0f);
    const std::vector<std::uint8_t> visible = camera_visibility(mesh, camera, T_scanner_camera, params);
    const Eigen::Isometry3f T_camera_scanner = T_scanner_camera.inverse().cast<float>();
    std::vector<Eigen::Vector3f> in_camera(mesh.size());
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        if (!visible[v]) continue;
        const Eigen::Vector3f p = T_camera_scanner * mesh.vertices[v];
        in_camera[v] = p;
        out.uv[v] = picture_uv(camera, p);
    }
    const float focal = static_cast<float>(std::min(camera.fx_px, camera.fy_px));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& [a, b, c] = mesh.triangles[t];
        if (!visible[a] || !visible[b] || !visible[c]) continue;
        // In the camera's frame, the camera at the origin: the normal of the triangle's front
        // (counter-clockwise seen from the scanner) faces the camera where the camera sees it.
        const Eigen::Vector3f centroid = (in_camera[a] + in_camera[b] + in_camera[c]) / 3.0f;
        const Eigen::Vector3f n = (in_camera[b] - in_camera[a]).cross(in_camera[c] - in_camera[a]);
        const float area2 = n.norm(), depth = centroid.norm();
        if (area2 <= 0.0f || depth <= 0.0f) continue;
        const float facing = -n.dot(centroid) / (area2 * depth);  // cos of the view angle
        if (facing <= 0.0f) continue;
        out.density_px_per_m[t] = focal * facing / depth;
    }
    return out;
}

}  // namespace nbv
