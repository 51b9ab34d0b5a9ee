#pragma once
// A clock seen through delays: samples y_k = offset + slope * x_k + delay_k with every delay >= 0
// (a device's reports stamped on the host when they arrive, a scanner's lines stamped when their
// last byte is read). Least squares would follow the delays' mean and their jitter; the line
// under all samples that lies closest to them (the minimum-delay fit: the lower convex hull's
// support line at the samples' mean x, as in clock synchronisation over networks) follows the
// least delayed ones and is unmoved by any later sample that waited longer. Pure.
#include <optional>
#include <span>

namespace nbv {

/// y = offset + slope * x.
struct LinearMap {
    double offset = 0.0;
    double slope = 1.0;
    double operator()(double x) const { return offset + slope * x; }
    /// x for a given y (slope != 0).
    double inverse(double y) const { return (y - offset) / slope; }
};

/// The line below every (x[k], y[k]) minimising the sum of the vertical distances to them; x
/// increasing. nullopt with fewer than two samples or x not strictly increasing.
std::optional<LinearMap> fit_minimum_delay(std::span<const double> x, std::span<const double> y);

}  // namespace nbv
