#include "nbv/engine/acquisition/point_grid.hpp"

#include <numeric>

namespace nbv {

int PointGrid::count_valid() const { return std::accumulate(valid.begin(), valid.end(), 0); }

PointGrid PointGrid::from_image(const DepthImage& image) {
    PointGrid grid;
    grid.rows = image.rows;
    grid.cols = image.cols;
    grid.xyz.assign(image.size(), Eigen::Vector3f::Zero());
    grid.valid.assign(image.size(), 0);
    grid.half_turn_wrap = image.wraps_half_turn();
    for (int i = 0; i < image.size(); ++i) {
        if (!image.valid(i)) continue;
        grid.xyz[i] = image.point(i);
        grid.valid[i] = 1;
    }
    return grid;
}

}  // namespace nbv
