#include "nbv/engine/exploration/odometry_uncertainty.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nbv {

OdometryUncertainty::OdometryUncertainty(OdometryNoise noise) : noise_(noise) {
    if (!(noise_.distance_sigma_per_m >= 0) || !(noise_.heading_sigma_rad_per_m >= 0) ||
        !(noise_.turn_sigma_per_rad >= 0)) {
        throw std::invalid_argument("odometry noise: sigmas must be >= 0");
    }
}

void OdometryUncertainty::reset() { covariance_.setZero(); }

void OdometryUncertainty::translate(double heading_rad, double distance_m) {
    if (!(distance_m >= 0)) throw std::invalid_argument("odometry: a move's distance must be >= 0");
    const double c = std::cos(heading_rad), s = std::sin(heading_rad), d = distance_m;
    // x' = x + d' cos(h + drift / 2), y' likewise, h' = h + drift, with d' = d (1 + e).
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    F(0, 2) = -d * s;
    F(1, 2) = d * c;
    const Eigen::Vector3d along(c, s, 0.0);                        // d (x', y', h') / d d', the distance's error
    const Eigen::Vector3d drift(-0.5 * d * s, 0.5 * d * c, 1.0);   // d (x', y', h') / d drift
    const double sigma_d = noise_.distance_sigma_per_m * d;
    const double sigma_drift = noise_.heading_sigma_rad_per_m * d;
    covariance_ = F * covariance_ * F.transpose() + sigma_d * sigma_d * along * along.transpose() +
                  sigma_drift * sigma_drift * drift * drift.transpose();
}

void OdometryUncertainty::rotate(double angle_rad) {
    const double sigma = noise_.turn_sigma_per_rad * std::abs(angle_rad);
    covariance_(2, 2) += sigma * sigma;
}

double OdometryUncertainty::position_sigma_m() const {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(covariance_.topLeftCorner<2, 2>());
    return std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
}

double OdometryUncertainty::heading_sigma_rad() const { return std::sqrt(std::max(0.0, covariance_(2, 2))); }

void OdometryTrack::rotate(double angle_rad) {
    turned_rad_ += std::abs(angle_rad);
    uncertainty_.rotate(angle_rad);
}

void OdometryTrack::translate(double heading_rad, double distance_m) {
    driven_m_ += distance_m;
    uncertainty_.translate(heading_rad, distance_m);
}

void OdometryTrack::reset() {
    uncertainty_.reset();
    driven_m_ = 0.0, turned_rad_ = 0.0;
}

void OdometryTrack::restore(const OdometryTrackState& s) {
    uncertainty_.restore(s.covariance);
    driven_m_ = s.driven_m, turned_rad_ = s.turned_rad;
}

}  // namespace nbv
