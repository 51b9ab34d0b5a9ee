#pragma once
// Depth images of analytic scenes, for engine tests that need exact geometry.
#include <functional>
#include <optional>

#include "nbv/engine/acquisition/depth_image.hpp"
#include "nbv/engine/math/random.hpp"

namespace nbv::testing {

/// Range along a unit scanner-frame direction, or nullopt for no echo.
using RangeFunction = std::function<std::optional<double>(const Eigen::Vector3d& dir)>;

inline DepthImage synthetic_image(const RangeFunction& range_of, double noise_sigma_m = 0.0,
                                  std::uint64_t seed = 1, const RosiGeometry& g = {}) {
    DepthImage image = DepthImage::empty(g);
    Rng rng(seed);
    for (int i = 0; i < image.size(); ++i) {
        const auto d = range_of(rosi_direction(image.alpha_rad[i], image.beta_rad[i]));
        if (!d) continue;
        image.range_m[i] = static_cast<float>(*d + rng.normal() * noise_sigma_m);
        image.remission[i] = 0.5f;
        image.status[i] = PointStatus::Valid;
    }
    return image;
}

/// Range to the plane n . p = offset (n unit) along dir, if it is in front.
inline std::optional<double> plane_range(const Eigen::Vector3d& dir, const Eigen::Vector3d& n,
                                         double offset) {
    const double denom = n.dot(dir);
    if (std::abs(denom) < 1e-9) return std::nullopt;
    const double t = offset / denom;
    if (t <= 0) return std::nullopt;
    return t;
}

/// A wall at z = 2 m for directions with y < 0 and a wall at z = 2.5 m for y >= 0: a 0.5 m
/// depth step along the scanner's y axis.
inline std::optional<double> step_scene(const Eigen::Vector3d& dir) {
    const double z = dir.y() < 0 ? 2.0 : 2.5;
    if (dir.z() < 0.7) return std::nullopt;  // a wall of about 4 x 4 m
    return z / dir.z();
}

}  // namespace nbv::testing
