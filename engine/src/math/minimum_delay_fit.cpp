#include "nbv/engine/math/minimum_delay_fit.hpp"

#include <vector>

namespace nbv {

std::optional<LinearMap> fit_minimum_delay(std::span<const double> x, std::span<const double> y) {
    const std::size_t n = x.size();
    if (n < 2 || y.size() != n) return std::nullopt;
    for (std::size_t k = 1; k < n; ++k) {
        if (!(x[k] > x[k - 1])) return std::nullopt;
    }
    // Relative to the first sample: host clocks in seconds since boot lose digits otherwise.
    const double x0 = x[0], y0 = y[0];
    const auto X = [&](std::size_t k) { return x[k] - x0; };
    const auto Y = [&](std::size_t k) { return y[k] - y0; };
    // The lower convex hull (monotone chain).
    std::vector<std::size_t> hull;
    for (std::size_t k = 0; k < n; ++k) {
        while (hull.size() >= 2) {
            const std::size_t a = hull[hull.size() - 2], b = hull.back();
            const double cross = (X(b) - X(a)) * (Y(k) - Y(a)) - (Y(b) - Y(a)) * (X(k) - X(a));
            if (cross > 0.0) break;  // a left turn: b stays on the lower hull
            hull.pop_back();
        }
        hull.push_back(k);
    }
    // The sum of y - line is n * (mean y - line(mean x)): least for the hull's edge over mean x.
    double mean_x = 0.0;
    for (std::size_t k = 0; k < n; ++k) mean_x += X(k);
    mean_x /= static_cast<double>(n);
    std::size_t e = 0;
    while (e + 2 < hull.size() && X(hull[e + 1]) < mean_x) ++e;
    const std::size_t a = hull[e], b = hull[e + 1];
    const double slope = (Y(b) - Y(a)) / (X(b) - X(a));
    // y - y0 = Y(a) + slope (x - x0 - X(a))
    return LinearMap{y0 + Y(a) - slope * (x0 + X(a)), slope};
}

}  // namespace nbv
