#pragma once
// Loop closing as in the paper (section II.C): a loop of depth images 0..n registered in a chain
// leaves an error, seen when the last image is registered against the first. The poses are
// corrected so that the product of the loop's transforms is the identity,
//     I = prod_{k=0}^{n-1} kM(k+1) * nM0,
// by spreading the correction along the loop: image k gets the fraction s = k / n of it, its
// translation linearly and its rotation by SLERP. The first image stays where it is, the last
// lands exactly where the closing registration puts it.
#include <Eigen/Geometry>
#include <vector>

namespace nbv {

/// Rotation from the identity toward q by the fraction s in [0, 1] (spherical interpolation).
Eigen::Quaterniond slerp_from_identity(const Eigen::Quaterniond& q, double s);

/// The loop's remaining error: T_first_last_measured^-1 * T_world_first^-1 * T_world_last (the
/// identity when the loop is closed).
Eigen::Isometry3d loop_error(const std::vector<Eigen::Isometry3d>& T_world_scan,
                             const Eigen::Isometry3d& T_first_last_measured);

/// Corrected poses (same order) such that T_world_first^-1 * T_world_last = T_first_last_measured.
/// Throws std::invalid_argument for fewer than two poses.
std::vector<Eigen::Isometry3d> distribute_loop_error(
    const std::vector<Eigen::Isometry3d>& T_world_scan,
    const Eigen::Isometry3d& T_first_last_measured);

}  // namespace nbv
