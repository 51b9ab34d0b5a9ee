#pragma once
// A point cloud taken about one sensor origin (an assembler's sweep of a rotating or tilting
// scanner, any scan pattern) as the engine's depth image: each point's range recomputed about the
// origin, its direction put into the RoSi cell it falls in (rosi_geometry.hpp: the row of its
// beta, the column of its alpha), the nearest point of a cell kept with its own angles, so the
// cell gives back the point exactly. The image holds the forward hemisphere (scanner z >= 0):
// points behind are left out (the mission turns for them), as are points beyond the geometry's
// range; cells no point fell in are NoReturn. Pure.
#include <Eigen/Core>
#include <vector>

#include "nbv/engine/acquisition/depth_image.hpp"

namespace nbv {

struct CloudImageReport {
    int points = 0;       ///< given
    int behind = 0;       ///< behind the scanner (z < 0)
    int out_of_range = 0; ///< closer than min_range_m or beyond max_range_m, or not finite
    int cells = 0;        ///< cells that got a point
};

/// `points` in the scanner frame (its origin the sensor's); `remission` empty or one per point,
/// in [0, 1].
DepthImage cloud_image(const std::vector<Eigen::Vector3f>& points, const std::vector<float>& remission,
                       const RosiGeometry& geometry, CloudImageReport* report = nullptr);

}  // namespace nbv
