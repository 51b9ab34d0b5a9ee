#pragma once
// How uncertain the odometry's estimate has become since the last registered image: the
// covariance of the planar pose error (x, y, heading) in the map frame, propagated through each
// commanded motion as in an EKF's prediction. A base whose heading drifts per metre driven puts
// the robot off sideways by about half the drift times the distance, so after one long straight
// drive the position error grows with the square of the distance, not linearly.
#include <Eigen/Core>

#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/robot_description.hpp"  // OdometryNoise

namespace nbv {

class OdometryUncertainty {
public:
    explicit OdometryUncertainty(OdometryNoise noise = {});

    /// The estimate was just registered: no odometry error since.
    void reset();
    /// Takes a covariance kept by a checkpoint (a resumed mission).
    void restore(const Eigen::Matrix3d& covariance) { covariance_ = covariance; }
    /// A straight move of `distance_m` (>= 0) starting at `heading_rad` (map frame).
    void translate(double heading_rad, double distance_m);
    /// A turn on the spot.
    void rotate(double angle_rad);

    /// Square root of the position covariance's largest eigenvalue [m].
    double position_sigma_m() const;
    double heading_sigma_rad() const;
    const Eigen::Matrix3d& covariance() const { return covariance_; }

private:
    OdometryNoise noise_;
    Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();  ///< of (x [m], y [m], heading [rad])
};

/// The odometry since a reference, as plain data (a checkpoint's): its propagated covariance and
/// how far the base drove and turned.
struct OdometryTrackState {
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of (x [m], y [m], heading [rad])
    double driven_m = 0.0;
    double turned_rad = 0.0;  ///< the turns' magnitudes summed
};

/// The odometry since a reference (the last registered image, the last image): its propagated
/// uncertainty and the distance driven and angle turned, which the correction bounds grow with.
class OdometryTrack {
public:
    explicit OdometryTrack(OdometryNoise noise = {}) : uncertainty_(noise) {}

    void rotate(double angle_rad);
    void translate(double heading_rad, double distance_m);
    void reset();
    OdometryTrackState state() const { return {uncertainty_.covariance(), driven_m_, turned_rad_}; }
    void restore(const OdometryTrackState& s);

    const OdometryUncertainty& uncertainty() const { return uncertainty_; }
    double driven_m() const { return driven_m_; }
    double turned_rad() const { return turned_rad_; }

private:
    OdometryUncertainty uncertainty_;
    double driven_m_ = 0.0;
    double turned_rad_ = 0.0;
};

}  // namespace nbv
