#include "nbv/engine/acquisition/colorize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nbv {
namespace {

struct ScreenPoint {
    float u, v, z;
};

// Fills the depth buffer with one triangle by barycentric interpolation of camera depth.
void rasterize(const ScreenPoint& a, const ScreenPoint& b, const ScreenPoint& c, int width,
               int height, std::vector<float>& depth) {
    const float area = (b.u - a.u) * (c.v - a.v) - (b.v - a.v) * (c.u - a.u);
    if (std::abs(area) < 1e-9f) return;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.u, b.u, c.u}))));
    const int x1 = std::min(width - 1, static_cast<int>(std::ceil(std::max({a.u, b.u, c.u}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.v, b.v, c.v}))));
    const int y1 = std::min(height - 1, static_cast<int>(std::ceil(std::max({a.v, b.v, c.v}))));
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            const float w0 = ((b.u - x) * (c.v - y) - (b.v - y) * (c.u - x)) / area;
            const float w1 = ((c.u - x) * (a.v - y) - (c.v - y) * (a.u - x)) / area;
            const float w2 = 1.0f - w0 - w1;
            if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f) continue;
            const float z = w0 * a.z + w1 * b.z + w2 * c.z;
            float& d = depth[y * width + x];
            d = std::min(d, z);
        }
    }
}

}  // namespace

std::vector<float> render_depth(const ScanMesh& mesh, const PinholeCamera& camera,
                                const Eigen::Isometry3d& T_camera_scanner) {
    const int w = camera.width_px, h = camera.height_px;
    std::vector<float> depth(static_cast<std::size_t>(w) * h,
                             std::numeric_limits<float>::infinity());
    const Eigen::Isometry3f T = T_camera_scanner.cast<float>();
    std::vector<ScreenPoint> screen(mesh.size());
    std::vector<std::uint8_t> in_front(mesh.size(), 0);
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        const Eigen::Vector3f p = T * mesh.vertices[v];
        if (p.z() <= 0.05f) continue;
        in_front[v] = 1;
        screen[v] = {static_cast<float>(camera.fx_px * p.x() / p.z() + camera.cx_px),
                     static_cast<float>(camera.fy_px * p.y() / p.z() + camera.cy_px), p.z()};
    }
    for (const auto& t : mesh.triangles) {
        if (!in_front[t[0]] || !in_front[t[1]] || !in_front[t[2]]) continue;
        rasterize(screen[t[0]], screen[t[1]], screen[t[2]], w, h, depth);
    }
    return depth;
}

std::vector<std::uint8_t> camera_visibility(const ScanMesh& mesh, const PinholeCamera& camera,
                                            const Eigen::Isometry3d& T_scanner_camera,
                                            const ColorizeParams& params) {
    const Eigen::Isometry3d T_camera_scanner = T_scanner_camera.inverse();
    const std::vector<float> depth = render_depth(mesh, camera, T_camera_scanner);
    std::vector<std::uint8_t> visible(mesh.size(), 0);
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        const Eigen::Vector3d p = T_camera_scanner * mesh.vertices[v].cast<double>();
        const auto px = camera.project(p);
        if (!px) continue;
        const int x = static_cast<int>(std::lround(px->x()));
        const int y = static_cast<int>(std::lround(px->y()));
        const float nearest = depth[y * camera.width_px + x];
        const double tolerance =
            params.occlusion_tolerance_m + params.occlusion_tolerance_per_m * p.z();
        visible[v] = !(p.z() > nearest + tolerance);
    }
    return visible;
}

void colorize(ScanMesh& mesh, const RgbImage& image, const PinholeCamera& camera,
              const Eigen::Isometry3d& T_scanner_camera, const ColorizeParams& params) {
    mesh.colors.resize(mesh.size());
    mesh.has_camera_color.assign(mesh.size(), 0);
    for (std::size_t v = 0; v < mesh.size(); ++v) mesh.colors[v] = remission_grey(mesh.remission[v]);
    if (image.empty()) return;
    const std::vector<std::uint8_t> visible =
        camera_visibility(mesh, camera, T_scanner_camera, params);
    const Eigen::Isometry3d T_camera_scanner = T_scanner_camera.inverse();
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        if (!visible[v]) continue;
        const auto px = camera.project(T_camera_scanner * mesh.vertices[v].cast<double>());
        const int x = std::clamp(static_cast<int>(std::lround(px->x())), 0, image.width - 1);
        const int y = std::clamp(static_cast<int>(std::lround(px->y())), 0, image.height - 1);
        const std::uint8_t* rgb = image.pixel(x, y);
        mesh.colors[v] = {rgb[0], rgb[1], rgb[2]};
        mesh.has_camera_color[v] = 1;
    }
}

}  // namespace nbv
