#include "nbv/engine/registration/loop_closing.hpp"

#include <stdexcept>

namespace nbv {

Eigen::Quaterniond slerp_from_identity(const Eigen::Quaterniond& q, double s) {
    return Eigen::Quaterniond::Identity().slerp(s, q.normalized());
}

Eigen::Isometry3d loop_error(const std::vector<Eigen::Isometry3d>& T_world_scan,
                             const Eigen::Isometry3d& T_first_last_measured) {
    return T_first_last_measured.inverse() * T_world_scan.front().inverse() * T_world_scan.back();
}

std::vector<Eigen::Isometry3d> distribute_loop_error(
    const std::vector<Eigen::Isometry3d>& T_world_scan,
    const Eigen::Isometry3d& T_first_last_measured) {
    if (T_world_scan.size() < 2) {
        throw std::invalid_argument("loop closing needs at least two poses");
    }
    const std::size_t n = T_world_scan.size() - 1;
    // Where the closing registration puts the last image, in the world.
    const Eigen::Isometry3d T_world_last_target = T_world_scan.front() * T_first_last_measured;
    const Eigen::Isometry3d& T_world_last = T_world_scan.back();
    const Eigen::Quaterniond rotation_correction(T_world_last_target.linear() *
                                                 T_world_last.linear().transpose());
    const Eigen::Vector3d translation_correction =
        T_world_last_target.translation() - T_world_last.translation();
    std::vector<Eigen::Isometry3d> corrected(T_world_scan.size());
    for (std::size_t k = 0; k <= n; ++k) {
        const double s = static_cast<double>(k) / n;
        Eigen::Isometry3d T = T_world_scan[k];
        T.linear() = slerp_from_identity(rotation_correction, s).toRotationMatrix() *
                     T_world_scan[k].linear();
        T.translation() = T_world_scan[k].translation() + s * translation_correction;
        corrected[k] = T;
    }
    return corrected;
}

}  // namespace nbv
