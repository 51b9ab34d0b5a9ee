#pragma once
// Angle helpers. All engine angles are radians; degrees appear only at the edges (CLI, files).
#include <cmath>
#include <numbers>

namespace nbv {

constexpr double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / std::numbers::pi; }

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double angle_rad) {
    double a = std::remainder(angle_rad, 2.0 * std::numbers::pi);
    if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
    return a;
}

}  // namespace nbv
