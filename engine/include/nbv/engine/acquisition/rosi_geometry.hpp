#pragma once
// The RoSi scanner (paper, section II.A): a SICK LMS200 whose scan plane turns continuously about
// its optical axis. In the scanner frame the rotation axis is +z (it points forward, where the
// robot wants the highest resolution); a beam at scan angle alpha on the scan line turned by beta
// hits the point
//     x = cos(beta) cos(alpha) d,   y = sin(beta) cos(alpha) d,   z = sin(alpha) d.
// alpha = 90 deg is the optical axis; the viewing cone spans alpha in [90 - cone/2, 90 + cone/2].
// A half turn of beta (180 deg) covers the cone once.
//
// Default sampling: the LMS200's 0.5 deg mode (360 points over a 180 deg line at 18.75 Hz) while
// the scan plane turns 180 deg in about 10 s, one line per degree: 180 lines x 360 points = 64800.
#include <Eigen/Core>

#include "nbv/engine/math/angles.hpp"

namespace nbv {

struct RosiGeometry {
    double alpha_step_rad = deg_to_rad(0.5);  ///< angular resolution along a scan line
    double cone_rad = deg_to_rad(180.0);      ///< viewing cone (100 or 180 deg on the LMS200)
    double beta_step_rad = deg_to_rad(1.0);   ///< rotation between two scan lines
    double beta_span_rad = deg_to_rad(180.0); ///< rotation per image
    double max_range_m = 8.0;                 ///< no echo beyond this range
    double min_range_m = 0.1;                 ///< closer returns are not trustworthy

    int lines() const;            ///< image rows (one per beta)
    int points_per_line() const;  ///< image columns (one per alpha)
    int size() const { return lines() * points_per_line(); }
    double alpha_rad(int column) const;
    double beta_rad(int line) const;
};

/// The paper's formula: scanner-frame point of range d at (alpha, beta).
inline Eigen::Vector3d rosi_point(double alpha_rad, double beta_rad, double range_m) {
    const double ca = std::cos(alpha_rad);
    return {std::cos(beta_rad) * ca * range_m, std::sin(beta_rad) * ca * range_m,
            std::sin(alpha_rad) * range_m};
}

/// Unit beam direction in the scanner frame.
inline Eigen::Vector3d rosi_direction(double alpha_rad, double beta_rad) {
    return rosi_point(alpha_rad, beta_rad, 1.0);
}

}  // namespace nbv
