#pragma once
// ICP with the paper's coarse-to-fine matching (section II.C). Both clouds are averaged into a
// pyramid of voxel grids, an octree's levels: the coarsest level holds the scene's contours and
// large structures, each finer level adds detail. ICP runs to convergence on one level, then goes
// on from there on the next finer one, down to the finest. Selection and matching are one stage:
// the surfels of the level are the selection, and pairs are found through a voxel hash of the
// target (grid-based pairing), never by brute force.
//
// The pairing distance carries remission and color besides geometry:
//     d^2 = |T p - q|^2 + lambda_r (r_p - r_q)^2 + lambda_c |c_p - c_q|^2,
// among the target surfels within the level's search radius whose normals agree. The error that
// is minimised, by Gauss-Newton with Cauchy kernels, is point-to-plane plus a remission term in
// the manner of colored ICP (Park, Zhou and Koltun, ICCV 2017):
//     E = sum (n_q . (T p - q))^2 + w_r sum (r_p - r_q - d_q . (T p - q))^2,
// where d_q is the target's remission gradient in its tangent plane. Where geometry alone slides
// (a corridor) the printed patterns in the remission hold the pose.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "nbv/engine/registration/surfel_cloud.hpp"
#include "nbv/engine/registration/voxel_hash.hpp"

namespace nbv {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

enum class IcpMetric {
    PointToPlane,  ///< n_q . (T p - q), plus the remission term: the default
    PointToPoint,  ///< |T p - q|^2 to the nearest point (Besl and McKay; PCL's default ICP)
};

/// How much a pair counts (before the robust kernel), from the raw points its two surfels average.
enum class SurfelWeighting {
    /// As many raw points as the source surfel averages: every measured point counts once, so
    /// the densely sampled near field decides. What a real scanner needs whose images bend a
    /// little with range (the 3DTK corridor's floors: docs/REGISTRATION.md).
    PointCount,
    /// The inverse variance of the residual of two means of n_p and n_q points with the same
    /// noise, n_p n_q / (n_p + n_q): the maximum-likelihood weight for independent range noise,
    /// where a far surfel of few points carries the rotation's lever arm (docs/PERFORMANCE.md).
    InverseVariance,
};

struct IcpParams {
    IcpMetric metric = IcpMetric::PointToPlane;
    /// Voxel sizes (m) of the pyramid, coarse to fine.
    std::vector<double> voxel_sizes_m = {0.4, 0.2, 0.1, 0.05};
    double search_radius_factor = 2.5;   ///< pairs within this many voxels at the coarsest level
    /// ... and within this many at the finer levels, which start from the coarser solution.
    double refine_search_radius_factor = 2.0;
    double max_normal_angle_rad = 0.8;   ///< about 45 deg between paired normals (point-to-plane)
    /// Cauchy kernel width in voxels of the level; 0 turns the robust kernel off.
    double kernel_scale_voxels = 0.5;
    double lambda_remission_m2 = 0.01;   ///< (m per unit remission)^2 in the pairing distance
    double lambda_color_m2 = 0.0;        ///< (m per unit color)^2; 0: color not used
    /// Weight of the remission residual against point-to-plane (m^2 per unit remission^2): a
    /// remission error of 0.05 counts like 1 cm. 0 turns the term off (geometry only).
    double remission_residual_weight = 0.04;
    /// The same at the finest level. Measured trade-off: 0.01 there halves the bias the
    /// remission's noise adds on a room pair (0.25 -> 0.09 mm, as PCL GICP), but lets one
    /// corridor slide of the 100 simulated pairs converge and be accepted; 0.04 keeps it failing.
    double finest_remission_residual_weight = 0.04;
    /// The pairs' weighting at the finest level; coarser levels weigh point counts (they find the
    /// basin, where the dense structures are the reliable ones).
    SurfelWeighting finest_weighting = SurfelWeighting::PointCount;
    /// With a value > 0, the target's remission gradients are shrunk towards zero where the
    /// neighbours do not support them against the remission noise: by max(0, 1 - min_f / F), F
    /// the gradient fit's explained variance (2 degrees of freedom) over the level's noise
    /// variance (remission_noise_quantile). On a surface of one material the sensor's noise
    /// alone fits gradients whose information, summed over thousands of pairs, holds a plain
    /// corridor's axis as if textured, and pulls an image toward the model's overlap (Freiburg
    /// 52: images slid 0.1-0.45 m back). Until session 13 F was taken against each surfel's own
    /// residual scatter; a tile's grout line (a ridge no plane fits) then made its real
    /// gradients look unsupported, and the built-in building's corridor lost its hold (88.7%
    /// at min_f 1). Against the level's noise the grout lines stand out and the noise does not
    /// (docs/PERFORMANCE.md, session 13). The mission sets 4; off (0) here.
    double remission_gradient_min_f = 0.0;
    /// The level's remission noise variance for that test: this quantile of the surfels' residual
    /// variances about their own gradient fits (most neighbourhoods hold one material).
    double remission_noise_quantile = 0.5;
    /// Levels coarser than this are skipped (the guess is known closer than their voxels); the
    /// first level run uses refine_search_radius_factor when it is not level 0.
    int first_level = 0;
    int max_iterations_per_level = 40;
    int threads = 0;  ///< 0: all cores; results do not depend on it
    double converged_translation_m = 1e-4;
    double converged_rotation_rad = 1e-5;
    // Acceptance of the result at the finest level:
    /// Pairs closer than this count as inliers; 0: two voxels of the finest level.
    double inlier_distance_m = 0.0;
    double min_overlap = 0.25;       ///< share of source surfels with a close partner
    /// The point-to-plane RMS of those pairs at most this many times the clouds' combined noise,
    /// sqrt(noise_t^2 + noise_s^2) (SurfelCloud::noise_m, measured in the clouds themselves;
    /// 1 mm where unknown). Measured at the truth: simulated image pairs 0.4 cm at 2.6 mm (1.5x),
    /// the real 3DTK corridor 3.3 cm at 11.4 mm (2.9x, a warp inside the old scanner's images that
    /// no rigid pose removes). 12 keeps the simulated images' limit where the absolute one was
    /// set for them (3 cm), and carries it to noisier sensors.
    double max_rms_noise_ratio = 12.0;
    /// Smallest eigenvalue of the information per pair (geometry plus the remission term),
    /// about the source's centroid, with rotations measured as displacements at the cloud's RMS
    /// radius (scale-free). Measured: a plain simulated corridor without remission 0.009-0.017,
    /// with remission ~0.1; rooms 0.06-0.17; the real 3DTK corridor 0.043.
    double min_information = 0.03;
    /// Where the pairs leave directions unconstrained (information below min_information, as
    /// along a plain corridor), solve only in the constrained ones and keep the guess in the
    /// others, and accept the result with at most max_degenerate_directions of them (its
    /// information says how little it measured there). Off: such a result fails.
    bool keep_guess_in_degenerate_directions = false;
    int max_degenerate_directions = 2;
    /// The source moves on the target frame's floor: only the yaw about its Z axis and the
    /// translation along X and Y are solved for; roll, pitch and height keep the guess's (a base
    /// on a flat floor knows them, its scanner's mount fixes them). The acceptance's information
    /// and degenerate directions are then those of the three solved ones. Off: all six.
    bool planar = false;
    /// In that mode, a direction counts as unconstrained below this information. Measured in a
    /// plain corridor (Freiburg 52): at 0.005 the few door jambs along it are solved for and
    /// the image slides slowly without converging; at min_information the guess is kept.
    double degenerate_direction_information = 0.03;
};

/// Why a registration's result is not believed; None where it is. The first five are the ICP's
/// own checks (IcpParams), the others ScanMap's against what the robot knows of its motion and
/// of the space the model's images saw through.
enum class Rejection {
    None,
    EmptyCloud,            ///< the target or the source has no surfel
    NotConverged,          ///< no convergence at the finest level within the iterations
    TooLittleOverlap,      ///< fewer paired source surfels than min_overlap
    ResidualTooLarge,      ///< RMS beyond max_rms_noise_ratio times the clouds' noise
    Degenerate,            ///< too little information in too many directions
    Tilted,                ///< tilted beyond what the floor allows
    CorrectionTooLarge,    ///< moved beyond the correction limit of the pose's uncertainty
    CorrectionImprobable,  ///< moved beyond the odometry covariance's planar sigmas
    SeenThrough,           ///< points where the model's images saw through
};
/// "none", "empty_cloud", "not_converged", "too_little_overlap", "residual_too_large",
/// "degenerate", "tilted", "correction_too_large", "correction_improbable", "seen_through".
const char* to_string(Rejection rejection);

struct IcpResult {
    Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
    Rejection rejection = Rejection::NotConverged;
    std::string failure;           ///< for people: the rejection with its figures; empty when accepted
    bool accepted() const { return rejection == Rejection::None; }
    int iterations = 0;            ///< over all levels
    int inliers = 0;               ///< pairs at the finest level
    double overlap = 0.0;          ///< inliers / source surfels at the finest level
    double rms_m = 0.0;
    /// The clouds' combined noise the RMS was judged against (see max_rms_noise_ratio).
    double noise_m = 0.0;
    /// RMS of the remission residuals r_p - r_q - d_q . (T p - q) of those pairs (0 when the
    /// remission term is off).
    double remission_rms = 0.0;
    /// The absolute residual of each of those pairs (point-to-plane distance, or the distance
    /// between the points with PointToPoint), in the source's order: what the result's support
    /// is judged by at the data's own noise (ScanMap's choice among starts).
    std::vector<float> residuals_m;
    /// Information of (rotation [rad], translation [m]) at the solution: J^T J / rms^2 over the
    /// pairs, applied on the left (T = exp(delta) * T_target_source). Its inverse is a covariance.
    Matrix6d information = Matrix6d::Zero();
    /// Directions the pairs did not constrain (see keep_guess_in_degenerate_directions).
    int degenerate_directions = 0;
};

/// A cloud prepared for registration: its voxel pyramid and hashes, built once and reused.
struct RegistrationTarget {
    std::vector<SurfelCloud> levels;  ///< each sorted by its hash's cells (contiguous cells)
    std::vector<VoxelHash> hashes;    ///< cell = the level's search radius
    std::vector<std::vector<Eigen::Vector3f>> remission_gradients;  ///< per level, per surfel [1/m]
};

RegistrationTarget prepare_target(const SurfelCloud& cloud, const IcpParams& params = {});
std::vector<SurfelCloud> prepare_source(const SurfelCloud& cloud, const IcpParams& params = {});

IcpResult register_icp(const RegistrationTarget& target, const std::vector<SurfelCloud>& source,
                       const Eigen::Isometry3d& T_target_source_guess,
                       const IcpParams& params = {});

/// Convenience: prepares both clouds and registers them.
IcpResult register_icp(const SurfelCloud& target, const SurfelCloud& source,
                       const Eigen::Isometry3d& T_target_source_guess,
                       const IcpParams& params = {});

}  // namespace nbv
