#include "nbv/engine/acquisition/mean_filter.hpp"

#include <stdexcept>

namespace nbv {
namespace {

// One box pass over valid cells along one image axis: `along_rows` picks the neighbours in the
// next and previous scan lines, otherwise along the line itself.
void box_pass(const PointGrid& grid, const std::vector<Eigen::Vector3f>& in,
              std::vector<Eigen::Vector3f>& out, int half, bool along_rows) {
    for (int r = 0; r < grid.rows; ++r) {
        for (int c = 0; c < grid.cols; ++c) {
            const int i = grid.index(r, c);
            if (!grid.valid[i]) continue;
            Eigen::Vector3f sum = Eigen::Vector3f::Zero();
            int n = 0;
            for (int k = -half; k <= half; ++k) {
                int j = -1;
                if (along_rows) {
                    j = grid.row_offset(r, c, k);
                } else if (c + k >= 0 && c + k < grid.cols) {
                    j = grid.index(r, c + k);
                }
                if (j < 0 || !grid.valid[j]) continue;
                sum += in[j];
                ++n;
            }
            out[i] = sum / static_cast<float>(n);
        }
    }
}

}  // namespace

PointGrid mean_filter(const PointGrid& grid, const MeanFilterParams& params) {
    if (params.width_b < 1 || params.width_b % 2 == 0) {
        throw std::invalid_argument("mean filter: width_b must be odd and positive");
    }
    if (params.iterations < 0 || params.delta_m < 0.0) {
        throw std::invalid_argument("mean filter: iterations and delta_m must not be negative");
    }
    const int half = params.width_b / 2;
    std::vector<Eigen::Vector3f> smoothed = grid.xyz;
    std::vector<Eigen::Vector3f> scratch = grid.xyz;
    for (int it = 0; it < params.iterations; ++it) {
        box_pass(grid, smoothed, scratch, half, /*along_rows=*/false);
        box_pass(grid, scratch, smoothed, half, /*along_rows=*/true);
    }
    PointGrid result = grid;
    const float delta_sq = static_cast<float>(params.delta_m * params.delta_m);
    for (int i = 0; i < grid.size(); ++i) {
        if (grid.valid[i] && (smoothed[i] - grid.xyz[i]).squaredNorm() < delta_sq) {
            result.xyz[i] = smoothed[i];
        }
    }
    return result;
}

}  // namespace nbv
