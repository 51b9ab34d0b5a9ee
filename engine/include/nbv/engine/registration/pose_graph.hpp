#pragma once
// Pose-graph optimisation over all registration constraints (beyond the paper, which closes each
// loop by SLERP alone). Each constraint's error is the left residual
//     e = log(T_a^-1 T_b * T_a_b_measured^-1)   (rotation, translation),
// weighted by the constraint's information; Ceres minimises the sum over all constraints with
// the first image held fixed.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "nbv/engine/registration/scan_map.hpp"

namespace nbv {

struct PoseGraphParams {
    int max_iterations = 50;
    int fixed_image = 0;               ///< held where it is (gauge freedom)
    /// Added to every information's diagonal (1 / (rad^2 or m^2)): keeps constraints from
    /// degenerate geometry (a corridor) solvable.
    double information_floor = 1.0;
};

struct PoseGraphResult {
    std::vector<Eigen::Isometry3d> T_map_scan;
    bool converged = false;
    int iterations = 0;
    double initial_cost = 0.0;
    double final_cost = 0.0;
    std::string message;   ///< the solver's termination message
};

/// The constraint's weighted residual at the given poses (for tests and reports).
Eigen::Matrix<double, 6, 1> constraint_error(const PoseConstraint& c, const Eigen::Isometry3d& T_map_a,
                                             const Eigen::Isometry3d& T_map_b);

/// Throws std::invalid_argument for constraints naming unknown images or a bad fixed_image.
PoseGraphResult optimise_pose_graph(const std::vector<Eigen::Isometry3d>& initial_T_map_scan,
                                    const std::vector<PoseConstraint>& constraints,
                                    const PoseGraphParams& params = {});

}  // namespace nbv
