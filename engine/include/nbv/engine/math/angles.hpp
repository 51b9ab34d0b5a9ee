#pragma once
// Angle helpers. All engine angles are radians; degrees appear only at the edges (CLI, files).
#include <cmath>
#if __cplusplus >= 202002L
#include <numbers>
#endif

namespace nbv {

// Also read as C++17 by the ROS 1 bridge (drivers/ros), whose message headers C++20 refuses.
#if __cplusplus >= 202002L
inline constexpr double kPi = std::numbers::pi;
#else
inline constexpr double kPi = 3.141592653589793238462643383279502884;
#endif

constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double angle_rad) {
    double a = std::remainder(angle_rad, 2.0 * kPi);
    if (a <= -kPi) a += 2.0 * kPi;
    return a;
}

}  // namespace nbv
