#pragma once
// The random draws of the building generator (internal): lengths on the 5 cm grid, chances,
// colours, all from one seeded nbv::Rng so that a seed gives the same building everywhere.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "nbv/engine/math/random.hpp"
#include "random_layout.hpp"

namespace nbv::assets {

class LayoutDraw {
public:
    explicit LayoutDraw(std::uint64_t seed) : rng_(seed, 0x6275696c64ULL) {}
    double uniform() { return rng_.uniform(); }
    double uniform(double lo, double hi) { return rng_.uniform(lo, hi); }
    /// A length in [lo, hi] on the 5 cm grid (lo when the range is empty).
    double length(double lo, double hi) {
        const double a = std::ceil(lo / kGrid - 1e-9), b = std::floor(hi / kGrid + 1e-9);
        if (b <= a) return a * kGrid;
        return (a + index(static_cast<int>(b - a) + 1)) * kGrid;
    }
    /// An integer in [0, n).
    int index(int n) { return std::min(n - 1, static_cast<int>(rng_.uniform() * n)); }
    bool chance(double p) { return rng_.uniform() < p; }
    double angle() { return rng_.uniform(-M_PI, M_PI); }
    Eigen::Vector3f pastel() {
        return {static_cast<float>(uniform(0.5, 0.95)), static_cast<float>(uniform(0.5, 0.95)),
                static_cast<float>(uniform(0.5, 0.95))};
    }
    template <typename T>
    void shuffle(std::vector<T>& v) {
        for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[index(static_cast<int>(i))]);
    }

    static constexpr double kGrid = 0.05;

private:
    Rng rng_;
};

/// Clutter, slanted corner walls and wall panels for every room of `layout` (random_furniture.cpp).
void furnish(RandomLayout& layout, LayoutDraw& draw);

}  // namespace nbv::assets
