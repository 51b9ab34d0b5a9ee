#pragma once
// The iterative mean filter of the paper (section II.B): the cartesian points are averaged with
// a box of width b along the scan lines, then along the rows, n times; the final point takes its
// smoothed value only where that lies within delta of the original point, so that edges and
// depth steps keep their shape while the range noise on surfaces drops.
#include "nbv/engine/acquisition/point_grid.hpp"

namespace nbv {

struct MeanFilterParams {
    int width_b = 3;        ///< odd box width in cells, along lines and along rows
    int iterations = 2;     ///< n
    double delta_m = 0.04;  ///< a smoothed point further than this from the original is rejected
};

/// Returns the filtered grid; invalid cells stay invalid and never contribute.
/// Throws std::invalid_argument for an even or non-positive width, negative n or delta.
PointGrid mean_filter(const PointGrid& grid, const MeanFilterParams& params = {});

}  // namespace nbv
