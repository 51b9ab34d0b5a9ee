#include "nbv/engine/acquisition/rosi_geometry.hpp"

#include <cmath>
#include <numbers>

namespace nbv {

int RosiGeometry::lines() const {
    return static_cast<int>(std::lround(beta_span_rad / beta_step_rad));
}

int RosiGeometry::points_per_line() const {
    return static_cast<int>(std::lround(cone_rad / alpha_step_rad));
}

// Samples sit at the centres of their angular bins, so no beam lies on the cone's rim.
double RosiGeometry::alpha_rad(int column) const {
    return std::numbers::pi / 2.0 - cone_rad / 2.0 + (column + 0.5) * alpha_step_rad;
}

double RosiGeometry::beta_rad(int line) const { return line * beta_step_rad; }

}  // namespace nbv
