// What a registration must satisfy to be believed (ScanMap::judge): the bound of the guess's
// uncertainty (CorrectionLimit) and the seen-through space of the images it is registered to.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fixed_text.hpp"
#include "nbv/engine/registration/scan_map.hpp"

namespace nbv {

double planar_correction_sigmas(const Eigen::Isometry3d& guess, const Eigen::Isometry3d& registered,
                                const Eigen::Matrix3d& covariance) {
    const Eigen::Matrix3d turn = registered.linear() * guess.linear().transpose();
    Eigen::Vector3d delta;
    delta.head<2>() = (registered.translation() - guess.translation()).head<2>();
    delta.z() = std::atan2(turn(1, 0), turn(0, 0));
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(covariance);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) {
        throw std::invalid_argument("planar_correction_sigmas: the covariance must be positive definite");
    }
    return std::sqrt(std::max(0.0, delta.dot(ldlt.solve(delta))));
}

void ScanMap::judge(IcpResult& r, FreeSpaceViolation& free_space, const SurfelCloud& cloud,
                    const Eigen::Isometry3d& guess, const std::optional<CorrectionLimit>& limit,
                    const std::vector<FreeSpaceReference>& references) const {
    if (r.accepted() && limit) {
        const Eigen::Isometry3d correction = guess.inverse() * r.T_target_source;
        const double moved = correction.translation().norm();
        const double turned = Eigen::AngleAxisd(correction.linear()).angle();
        const double tilt = std::acos(std::clamp(
            (r.T_target_source.linear() * guess.linear().transpose())(2, 2), -1.0, 1.0));
        if (tilt > limit->tilt_rad) {
            r.rejection = Rejection::Tilted;
            r.failure = "the registration tilted the image " + fixed(tilt * 180.0 / M_PI, 2) +
                        " deg from its guess's vertical, more than the floor allows (" +
                        fixed(limit->tilt_rad * 180.0 / M_PI, 2) + " deg)";
        } else if (moved > limit->translation_m || turned > limit->rotation_rad) {
            r.rejection = Rejection::CorrectionTooLarge;
            r.failure = "the registration moved the image " + fixed(moved, 3) + " m, " +
                        fixed(turned * 180.0 / M_PI, 2) + " deg from its guess, more than its "
                        "uncertainty allows (" + fixed(limit->translation_m, 3) + " m, " +
                        fixed(limit->rotation_rad * 180.0 / M_PI, 2) + " deg)";
        } else if (limit->max_planar_sigmas > 0) {
            const double sigmas = planar_correction_sigmas(guess, r.T_target_source, limit->planar_covariance);
            if (sigmas > limit->max_planar_sigmas) {
                r.rejection = Rejection::CorrectionImprobable;
                r.failure = "the registration moved the image " + fixed(moved, 3) + " m, " +
                            fixed(turned * 180.0 / M_PI, 2) + " deg from its guess: " +
                            fixed(sigmas, 1) + " sigma of the odometry's uncertainty (at most " +
                            fixed(limit->max_planar_sigmas, 1) + ")";
            }
        }
    }
    if (r.accepted() && !references.empty()) {
        free_space = free_space_violation(cloud, r.T_target_source, references, params_.free_space);
        if (free_space.share() > params_.free_space.max_violation_share) {
            r.rejection = Rejection::SeenThrough;
            r.failure = "the registration puts " + fixed(100.0 * free_space.share(), 2) +
                        "% of the image's points where the model's images saw through (at most " +
                        fixed(100.0 * params_.free_space.max_violation_share, 1) + "%)";
        }
    }
}

}  // namespace nbv
