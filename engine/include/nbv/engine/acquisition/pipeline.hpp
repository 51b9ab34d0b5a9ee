#pragma once
// Acquisition pipeline (paper, section II.B): invalid points, the iterative mean filter,
// triangulation with grid normals, remission and camera color, in that order.
#include "nbv/engine/acquisition/colorize.hpp"
#include "nbv/engine/acquisition/invalid_points.hpp"
#include "nbv/engine/acquisition/mean_filter.hpp"
#include "nbv/engine/acquisition/triangulation.hpp"

namespace nbv {

struct AcquisitionParams {
    InvalidPointParams invalid{};
    MeanFilterParams filter{};
    TriangulationParams triangulation{};
    ColorizeParams color{};
};

struct ProcessedScan {
    DepthImage image;  ///< with the status of every invalid cell set
    ScanMesh mesh;     ///< scanner frame
    InvalidPointCounts invalid{};
    int unreflected_beams = 0;  ///< beams with no echo within the range
};

/// Runs the pipeline on one depth image; `camera_image` may be empty (remission grey only).
ProcessedScan process_depth_image(DepthImage image, const RgbImage& camera_image,
                                  const RobotDescription& robot,
                                  const AcquisitionParams& params = {});

}  // namespace nbv
