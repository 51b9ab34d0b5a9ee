#include "nbv/engine/exploration/localizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace nbv {

void LocalizerParams::validate() const {
    if (!(correction_sigmas >= 0)) {
        throw std::invalid_argument("LocalizerParams: correction_sigmas must be >= 0");
    }
    if (!(correction_max_planar_sigmas >= 0)) {
        throw std::invalid_argument("LocalizerParams: correction_max_planar_sigmas must be >= 0 (0: not checked)");
    }
    if (!(max_tilt_rad > 0)) {
        throw std::invalid_argument("LocalizerParams: max_tilt_rad must be > 0 (infinity: no check)");
    }
    if (!(relocalise_heading_sigma_rad >= 0) || !(relocalise_min_step_m > 0)) {
        throw std::invalid_argument(
            "LocalizerParams: relocalise_heading_sigma_rad must be >= 0 and relocalise_min_step_m > 0");
    }
    if (!(door_position_sigma_m >= 0)) {
        throw std::invalid_argument("LocalizerParams: door_position_sigma_m must be >= 0 (0: off)");
    }
}

namespace {

Pose2 robot_pose(const Eigen::Isometry3d& T_map_scan, const Eigen::Isometry3d& T_robot_scanner) {
    const Eigen::Isometry3d T_map_robot = T_map_scan * T_robot_scanner.inverse();
    const Eigen::Vector3d forward = T_map_robot.linear().col(0);
    return {T_map_robot.translation().x(), T_map_robot.translation().y(), std::atan2(forward.y(), forward.x())};
}

}  // namespace

Pose2 robot_pose_from_scan(const Eigen::Isometry3d& T_map_scan, const RobotDescription& robot) {
    return robot_pose(T_map_scan, robot.T_robot_scanner);
}

double floor_z_from_scan(const Eigen::Isometry3d& T_map_scan, const RobotDescription& robot) {
    return (T_map_scan * robot.T_robot_scanner.inverse()).translation().z();
}

Localizer::Localizer(LocalizerParams params, const RobotDescription& robot, double floor_z_m, const Pose2& odometry)
    : params_(params),
      noise_(robot.odometry),
      T_robot_scanner_(robot.T_robot_scanner),
      floor_z_m_(floor_z_m),
      anchor_(odometry),
      odometry_at_anchor_(odometry),
      since_anchor_(robot.odometry),
      since_image_(robot.odometry) {
    params_.validate();
}

Pose2 Localizer::pose(const Pose2& odometry) const { return anchor_ * (odometry_at_anchor_.inverse() * odometry); }

void Localizer::turned(double angle_rad) {
    since_anchor_.rotate(angle_rad);
    since_image_.rotate(angle_rad);
}

void Localizer::drove(double heading_rad, double distance_m) {
    since_anchor_.translate(heading_rad, distance_m);
    since_image_.translate(heading_rad, distance_m);
}

CorrectionLimit Localizer::correction_limit(const Pose2& odometry) const { return limit_for(odometry, since_anchor_); }

CorrectionLimit Localizer::limit_since_image(const Pose2& odometry) const { return limit_for(odometry, since_image_); }

CorrectionLimit Localizer::limit_for(const Pose2& odometry, const OdometryTrack& since) const {
    const LocalizerParams& p = params_;
    const OdometryUncertainty& uncertainty = since.uncertainty();
    const double driven_m = since.driven_m(), turned_rad = since.turned_rad();
    CorrectionLimit limit;
    limit.translation_m = p.correction_base_m + p.correction_per_m * driven_m;
    limit.rotation_rad = p.correction_base_rad + p.correction_rad_per_m * driven_m + p.correction_rad_per_rad * turned_rad;
    limit.translation_m = std::max(limit.translation_m, p.correction_base_m + p.correction_sigmas * uncertainty.position_sigma_m());
    limit.rotation_rad = std::max(limit.rotation_rad, p.correction_base_rad + p.correction_sigmas * uncertainty.heading_sigma_rad());
    limit.tilt_rad = p.max_tilt_rad;
    if (p.correction_max_planar_sigmas > 0) {
        // The robot's (x, y, heading) covariance moved to the scanner ahead of it: a heading
        // error also moves the scanner sideways by the mount's lever arm.
        const Eigen::Isometry3d T_map_robot = pose(odometry).to_isometry(floor_z_m_);
        const Eigen::Vector3d lever = T_map_robot.linear() * T_robot_scanner_.translation();
        Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
        J(0, 2) = -lever.y(), J(1, 2) = lever.x();
        const double base_m = p.correction_base_m / 3.0, base_rad = p.correction_base_rad / 3.0;
        limit.planar_covariance = J * uncertainty.covariance() * J.transpose() +
                                  Eigen::Vector3d(base_m * base_m, base_m * base_m, base_rad * base_rad).asDiagonal().toDenseMatrix();
        limit.max_planar_sigmas = p.correction_max_planar_sigmas;
    }
    return limit;
}

CorrectionLimit Localizer::hypothesis_limit() const {
    return {params_.correction_base_m, params_.correction_base_rad, params_.max_tilt_rad};
}

CorrectionLimit Localizer::ring_limit() const {
    return {params_.correction_base_m, params_.correction_base_rad + params_.correction_rad_per_rad * 2.0 * M_PI,
            params_.max_tilt_rad};
}

CorrectionLimit Localizer::look_back_limit(CorrectionLimit first) const {
    const double turn_rad = params_.correction_rad_per_rad * M_PI;
    first.rotation_rad += turn_rad;
    first.planar_covariance(2, 2) += turn_rad * turn_rad / 9.0;
    return first;
}

OdometryMeasurement Localizer::odometry_since_image(int from, const Eigen::Isometry3d& T_map_from,
                                                    const Pose2& odometry) const {
    const double z = floor_z_m_;
    const Eigen::Isometry3d& T_rs = T_robot_scanner_;
    OdometryMeasurement m;
    m.from = from;
    m.T_from_to = (odometry_at_image_.to_isometry(z) * T_rs).inverse() * (odometry.to_isometry(z) * T_rs);
    // The planar covariance (x, y, heading of the robot, map frame) as a left perturbation of the
    // scanner's pose in the map: a heading error psi about the robot's position p moves it by
    // (psi p.y, -psi p.x) about the map's origin. Below the odometry's noise, a floor: a
    // millimetre and a hundredth of a degree. Height, roll and pitch are the flat floor's and
    // the mount's (a third of max_tilt_rad, a centimetre): the planar registrations leave them
    // to this chain.
    const Pose2 now = pose(odometry);
    const Eigen::Vector2d p = now.translation();
    const Eigen::Vector3d p_scan = (now.to_isometry(z) * T_rs).translation();
    Eigen::Matrix<double, 6, 3> J = Eigen::Matrix<double, 6, 3>::Zero();
    J(2, 2) = 1.0;
    J(3, 0) = 1.0, J(3, 2) = p.y();
    J(4, 1) = 1.0, J(4, 2) = -p.x();
    const Eigen::Matrix3d planar = since_image_.uncertainty().covariance() +
                                   Eigen::Vector3d(1e-6, 1e-6, std::pow(deg_to_rad(0.01), 2)).asDiagonal().toDenseMatrix();
    Matrix6d covariance = J * planar * J.transpose();
    const double tilt = params_.max_tilt_rad / 3.0;
    for (int axis = 0; axis < 2; ++axis) {  // about the scanner: delta = (w, -w x p_scan)
        Eigen::Matrix<double, 6, 1> d;
        const Eigen::Vector3d w = Eigen::Vector3d::Unit(axis);
        d << w, -w.cross(p_scan);
        covariance += tilt * tilt * d * d.transpose();
    }
    covariance(5, 5) += 0.01 * 0.01;
    m.information = information_in_frame(covariance.inverse(), T_map_from);
    return m;
}

void Localizer::image_taken(const Pose2& odometry) {
    odometry_at_image_ = odometry;
    since_image_.reset();
}

void Localizer::anchor(const Eigen::Isometry3d& T_map_scan, const Pose2& odometry) {
    rebase(T_map_scan, odometry);
    since_anchor_.reset();
}

void Localizer::rebase(const Eigen::Isometry3d& T_map_scan, const Pose2& odometry) {
    anchor_ = robot_pose(T_map_scan, T_robot_scanner_);
    odometry_at_anchor_ = odometry;
}

double Localizer::relocalise_reach_m() const {
    const double bound = params_.relocalise_heading_sigma_rad, per_m = noise_.heading_sigma_rad_per_m;
    if (!(bound > 0) || !(per_m > 0)) return std::numeric_limits<double>::infinity();
    const double sigma = since_anchor_.uncertainty().heading_sigma_rad();
    const double room = bound * bound - sigma * sigma;
    return std::max(params_.relocalise_min_step_m, room > 0 ? std::sqrt(room) / per_m : 0.0);
}

bool Localizer::needs_door_image() const {
    return params_.door_position_sigma_m > 0 && position_sigma_m() > params_.door_position_sigma_m;
}

void Localizer::save(MissionCheckpoint& c, const Pose2& odometry) const {
    c.estimate = pose(odometry);
    c.odometry_since_image = odometry_at_image_.inverse() * odometry;
    c.since_anchor = since_anchor_.state();
    c.since_image = since_image_.state();
}

void Localizer::restore(const MissionCheckpoint& c, const Pose2& odometry) {
    anchor_ = c.estimate;
    odometry_at_anchor_ = odometry;
    odometry_at_image_ = odometry * c.odometry_since_image.inverse();
    since_anchor_.restore(c.since_anchor);
    since_image_.restore(c.since_image);
}

void move_checkpoint(MissionCheckpoint& c, const Pose2& delta, const OdometryNoise& noise) {
    const double distance = delta.translation().norm();
    const double bearing = distance > 1e-9 ? std::atan2(delta.y_m, delta.x_m) : 0.0;
    const double turn_after = wrap_angle(delta.yaw_rad - bearing);
    for (OdometryTrackState* since : {&c.since_anchor, &c.since_image}) {
        OdometryTrack t(noise);
        t.restore(*since);
        t.rotate(bearing);
        t.translate(c.estimate.yaw_rad + bearing, distance);
        t.rotate(turn_after);
        *since = t.state();
    }
    c.estimate = c.estimate * delta;
    c.odometry_since_image = c.odometry_since_image * delta;
}

}  // namespace nbv
