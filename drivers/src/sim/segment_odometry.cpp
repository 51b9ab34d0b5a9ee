#include "nbv/drivers/sim/segment_odometry.hpp"

#include <cmath>

#include "nbv/engine/math/angles.hpp"

namespace nbv::drivers {

SegmentOdometry::SegmentOdometry(OdometryNoise noise, const Pose2& start, std::uint64_t seed)
    : noise_(noise), pose_(start), rng_(seed) {}

void SegmentOdometry::step(double distance_m, double turn_rad) {
    const int kind = distance_m != 0.0 ? (distance_m > 0 ? 1 : -1) : turn_rad != 0.0 ? (turn_rad > 0 ? 2 : -2) : 0;
    if (kind != kind_) {  // a new segment: its errors, as one motion's
        kind_ = kind;
        scale_ = normal_(rng_) * noise_.distance_sigma_per_m;
        drift_per_m_ = normal_(rng_) * noise_.heading_sigma_rad_per_m;
        turn_scale_ = normal_(rng_) * noise_.turn_sigma_per_rad;
    }
    if (kind == 0) return;
    if (turn_rad != 0.0) pose_.yaw_rad = wrap_angle(pose_.yaw_rad + turn_rad * (1.0 + turn_scale_));
    if (distance_m != 0.0) {
        // The drift acts along the way: half of it bends this step, all of it stays in the heading.
        const double drift = drift_per_m_ * std::abs(distance_m), yaw_mid = pose_.yaw_rad + 0.5 * drift;
        pose_.x_m += distance_m * (1.0 + scale_) * std::cos(yaw_mid);
        pose_.y_m += distance_m * (1.0 + scale_) * std::sin(yaw_mid);
        pose_.yaw_rad = wrap_angle(pose_.yaw_rad + drift);
    }
}

}  // namespace nbv::drivers
