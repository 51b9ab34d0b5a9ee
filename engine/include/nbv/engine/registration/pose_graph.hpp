#pragma once
// Pose-graph optimisation over all registration constraints (beyond the paper, which closes each
// loop by SLERP alone). Each constraint's error is the left residual
//     e = log(T_a^-1 T_b * T_a_b_measured^-1)   (rotation, translation),
// weighted by the constraint's information; Ceres minimises the sum over all constraints with
// the first image held fixed.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "nbv/engine/registration/icp.hpp"

namespace nbv {

/// A relative pose measured between two images: T_a_b with the information of (rotation [rad],
/// translation [m]) as a left perturbation of T_a_b (see IcpResult::information).
struct PoseConstraint {
    int a = 0;
    int b = 0;
    Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();
    Matrix6d information = Matrix6d::Identity();
    enum class Source { Registration, Odometry, LoopClosure } source = Source::Registration;
};

struct PoseGraphParams {
    int max_iterations = 50;
    int fixed_image = 0;               ///< held where it is (gauge freedom)
    /// Added to every information's diagonal (1 / (rad^2 or m^2)): keeps constraints from
    /// degenerate geometry (a corridor) solvable.
    double information_floor = 1.0;
    /// Outliers: with a value > 0, registration and loop-closure constraints are robust (a Cauchy
    /// loss of this scale in chi-square units) and, after each solve, the one whose chi-square
    /// (e^T information e at the solution) exceeds it most is left out and the graph solved again,
    /// up to max_rejections times. Odometry constraints are never left out: they hold the chain
    /// where registrations disagree. 16.3 is chi-square's 99.9% quantile for three degrees of
    /// freedom, a planar registration's (yaw, x, y). 0: plain least squares over all.
    double outlier_chi2 = 0.0;
    int max_rejections = 5;
};

struct PoseGraphResult {
    std::vector<Eigen::Isometry3d> T_map_scan;
    bool converged = false;
    int iterations = 0;
    double initial_cost = 0.0;
    double final_cost = 0.0;
    std::string message;   ///< the solver's termination message
    /// Per constraint (in the order given): its chi-square at the solution, and whether it was
    /// left out as an outlier (see PoseGraphParams::outlier_chi2).
    std::vector<double> chi2;
    std::vector<bool> rejected;
};

/// The constraint's weighted residual at the given poses (for tests and reports).
Eigen::Matrix<double, 6, 1> constraint_error(const PoseConstraint& c, const Eigen::Isometry3d& T_map_a,
                                             const Eigen::Isometry3d& T_map_b);

/// Throws std::invalid_argument for constraints naming unknown images or a bad fixed_image.
PoseGraphResult optimise_pose_graph(const std::vector<Eigen::Isometry3d>& initial_T_map_scan,
                                    const std::vector<PoseConstraint>& constraints,
                                    const PoseGraphParams& params = {});

}  // namespace nbv
