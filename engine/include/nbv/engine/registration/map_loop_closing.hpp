#pragma once
// Closing a loop in a ScanMap: the loop's last image is registered against its first one alone,
// and the difference to the chained poses (the loop error) is removed, either as in the paper,
// spread over the loop's images (translations linearly, rotations by SLERP; images after the
// loop follow its last image rigidly), or by a pose-graph optimisation over all constraints.
#include <string>

#include "nbv/engine/registration/pose_graph.hpp"
#include "nbv/engine/registration/scan_map.hpp"

namespace nbv {

enum class LoopClosingMethod { Slerp, PoseGraph };

struct LoopClosure {
    int first = 0;
    int last = 0;
    bool closed = false;
    std::string failure;             ///< why the loop was not closed
    IcpResult registration;          ///< last against first
    Eigen::Isometry3d error_before = Eigen::Isometry3d::Identity();  ///< see loop_error()
    Eigen::Isometry3d error_after = Eigen::Isometry3d::Identity();
};

/// Registers image `last` against image `first` and, when that succeeds, corrects the map's
/// poses by `method` (the map's revision changes). A failed registration leaves the map as it is.
LoopClosure close_loop(ScanMap& map, int first, int last, LoopClosingMethod method,
                       const PoseGraphParams& graph_params = {});

/// Earlier images that image `index` revisits: at least min_gap images before it, their origin
/// within distance_m of its own, not yet linked to it by a constraint; nearest first.
std::vector<int> loop_candidates(const ScanMap& map, int index, double distance_m, int min_gap);

}  // namespace nbv
