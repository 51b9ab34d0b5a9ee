#pragma once
// Cartesian points on the depth image's grid: the valid cells of a DepthImage, converted by the
// paper's formula, with the grid kept so that neighbours are found by index, never by search.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "nbv/engine/acquisition/depth_image.hpp"

namespace nbv {

struct PointGrid {
    int rows = 0;
    int cols = 0;
    std::vector<Eigen::Vector3f> xyz;  ///< scanner frame; meaningless where !valid
    std::vector<std::uint8_t> valid;
    bool half_turn_wrap = false;  ///< see DepthImage::wraps_half_turn()

    int index(int row, int col) const { return row * cols + col; }
    /// The cell `k` rows from (row, col), across the half-turn seam where the image wraps;
    /// -1 beyond the image.
    int row_offset(int row, int col, int k) const {
        int r = row + k;
        if (r >= 0 && r < rows) return index(r, col);
        if (!half_turn_wrap) return -1;
        r = r < 0 ? r + rows : r - rows;
        if (r < 0 || r >= rows) return -1;
        return index(r, cols - 1 - col);
    }
    int size() const { return rows * cols; }
    int count_valid() const;

    static PointGrid from_image(const DepthImage& image);
};

}  // namespace nbv
