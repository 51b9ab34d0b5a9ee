#pragma once
// A pinhole camera with OpenCV's axes (x right, y down, z forward) and plain image buffers, so
// the engine never needs an image library.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace nbv {

struct PinholeCamera {
    int width_px = 640;
    int height_px = 480;
    double fx_px = 500.0;
    double fy_px = 500.0;
    double cx_px = 319.5;
    double cy_px = 239.5;

    /// Pixel of a camera-frame point, if it lies in front of the camera and inside the image.
    std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const {
        if (p_camera.z() <= 1e-6) return std::nullopt;
        const double u = fx_px * p_camera.x() / p_camera.z() + cx_px;
        const double v = fy_px * p_camera.y() / p_camera.z() + cy_px;
        if (u < 0.0 || v < 0.0 || u > width_px - 1.0 || v > height_px - 1.0) return std::nullopt;
        return Eigen::Vector2d(u, v);
    }
    /// Unit ray through pixel (u, v) in the camera frame.
    Eigen::Vector3d ray(double u, double v) const {
        return Eigen::Vector3d((u - cx_px) / fx_px, (v - cy_px) / fy_px, 1.0).normalized();
    }
};

/// An 8-bit RGB image, row-major, 3 bytes a pixel.
struct RgbImage {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;

    bool empty() const { return width == 0 || height == 0; }
    const std::uint8_t* pixel(int x, int y) const { return &rgb[3 * (y * width + x)]; }
    std::uint8_t* pixel(int x, int y) { return &rgb[3 * (y * width + x)]; }
};

/// A float intensity image in [0, 1], row-major.
struct GrayImage {
    int width = 0;
    int height = 0;
    std::vector<float> value;

    float at(int x, int y) const { return value[y * width + x]; }
    /// Bilinear sample; (u, v) must lie inside [0, width-1] x [0, height-1].
    float bilinear(double u, double v) const;
};

GrayImage to_gray(const RgbImage& image);

}  // namespace nbv
