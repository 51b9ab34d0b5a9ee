#pragma once
// The robot's pose estimate between registered images, and what it allows a registration: the
// last registered image's pose (the anchor) moved on by the base's odometry since, the
// odometry's propagated uncertainty (odometry_uncertainty.hpp) since the anchor and since the
// last image, the correction bound each new image's registration is judged by, the odometry's
// edge for the map's pose graph, and where a drive must stop for an image before the estimate
// grows too uncertain. Pure: it is told the odometry readings and the registered poses; the
// mission (mission.hpp) drives the base and takes the images.
#include <Eigen/Geometry>

#include "nbv/engine/exploration/mission_checkpoint.hpp"
#include "nbv/engine/exploration/odometry_uncertainty.hpp"
#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/math/pose2.hpp"
#include "nbv/engine/registration/scan_map.hpp"
#include "nbv/engine/robot_description.hpp"

namespace nbv {

struct LocalizerParams {
    /// A registration may correct the odometry guess by at most these bounds: a base part and
    /// one per metre driven and per radian turned since the last registered image (about three
    /// sigma of the simulated base's odometry over the short moves between views) ...
    double correction_base_m = 0.15;
    double correction_per_m = 0.08;
    double correction_base_rad = 0.05;
    double correction_rad_per_m = 0.06;
    double correction_rad_per_rad = 0.04;
    /// ... or, where larger, the base part plus correction_sigmas of the odometry's propagated
    /// uncertainty (with the robot's RobotDescription::odometry): after a long straight drive
    /// the heading's drift puts the robot off sideways by a multiple the linear bound does not
    /// allow (Freiburg 52, seed 4: 16 m to a door and 2 m through it, 1.63 m off, the right
    /// correction refused).
    double correction_sigmas = 3.0;
    /// A correction may also measure at most this many sigma (Mahalanobis, planar) in the
    /// odometry's propagated covariance of the scanner, plus a base of a third of
    /// correction_base_m and correction_base_rad (5 cm, 1 deg). The norm bounds above let an
    /// image slide along a plain corridor toward the earlier images, where the overlap grows:
    /// Freiburg 52, the first image 3.5-4.5 m down the corridor registered 0.39-0.45 m back
    /// (seeds 2 and 4), where the odometry knows the distance driven to 7-9 cm. 0: not checked.
    double correction_max_planar_sigmas = 4.0;
    /// The base stands on the grid's flat floor, so its roll and pitch are the guess's: a
    /// registration that tilts the image further is not believed. A tilt of 1 deg lifts the
    /// floor 7 cm at 4 m, where the grid then sees low obstacles (Freiburg 52: corridor images
    /// tilted 0.5-1.5 deg where their weakest direction mixed the corridor's axis with pitch,
    /// and phantom obstacles closed the corridor). Infinity: no such check.
    double max_tilt_rad = deg_to_rad(0.5);
    /// A long drive stops for an image where the odometry's heading sigma since the last
    /// registered image would pass this, and goes on from the corrected estimate (at least
    /// relocalise_min_step_m between such stops). The heading drifts about 1 deg per metre: a
    /// 14 m approach to a door left a ring 8.8 deg off, which it then registered wrongly
    /// (Freiburg 52). 0: no stops.
    double relocalise_heading_sigma_rad = deg_to_rad(5.0);
    double relocalise_min_step_m = 2.0;
    /// Before crossing a door, an image at the approach point where the odometry's position
    /// sigma since the last registered image passes this: a door leaves the footprint a few
    /// centimetres on each side (Freiburg 52: 6.6 m after the last image, the estimate was 32 cm
    /// off at the approach and the jamb stopped the crossing). 0: no such image.
    double door_position_sigma_m = 0.05;

    /// Throws std::invalid_argument naming the first value out of range.
    void validate() const;
};

class Localizer {
public:
    /// The estimate starts at the base's odometry reading `odometry` (the map's frame is the
    /// first image's, so the two agree until then). `floor_z_m`: the grid's floor, the height
    /// the robot's planar pose stands at.
    Localizer(LocalizerParams params, const RobotDescription& robot, double floor_z_m, const Pose2& odometry);

    const LocalizerParams& params() const { return params_; }
    /// The estimate for the base's odometry reading `odometry` (taken now).
    Pose2 pose(const Pose2& odometry) const;

    /// The base turned on the spot / drove straight from `heading_rad` (map frame).
    void turned(double angle_rad);
    void drove(double heading_rad, double distance_m);

    /// The bound for the registration of an image taken now at `odometry`.
    CorrectionLimit correction_limit(const Pose2& odometry) const;
    /// The bound for the registration of an image taken now at `odometry`, about the last
    /// image's pose moved on by the odometry since: that image's own registration, refused by
    /// its bound, tested by this one (Mission: two images that agree).
    CorrectionLimit limit_since_image(const Pose2& odometry) const;
    /// The bound for an image registered again from where its own registration converged: the
    /// base parts of the bounds (the registration's own scatter).
    CorrectionLimit hypothesis_limit() const;
    /// The bound for a ring's images registered again against the whole ring (a full turn).
    CorrectionLimit ring_limit() const;
    /// The bound for a look back taken after an image registered with `first`: that image
    /// measured nothing along the direction it left, so the position is as uncertain as before
    /// it, plus the half turn's heading.
    CorrectionLimit look_back_limit(CorrectionLimit first) const;
    /// What the odometry measured from the last image (`from`, at T_map_from in the map) to the
    /// reading `odometry` (the map's graph edge), with the information of its covariance.
    OdometryMeasurement odometry_since_image(int from, const Eigen::Isometry3d& T_map_from, const Pose2& odometry) const;

    /// An image was taken at `odometry` (the odometry's edges start again from it).
    void image_taken(const Pose2& odometry);
    /// An image at `odometry` registered at T_map_scan (or the map's frame was defined by it):
    /// the estimate starts again there, with no odometry error since.
    void anchor(const Eigen::Isometry3d& T_map_scan, const Pose2& odometry);
    /// An image that did not register: the estimate moves to its pose (the odometry's, or the
    /// graph's solution) and keeps the uncertainty accumulated since the last anchor.
    void rebase(const Eigen::Isometry3d& T_map_scan, const Pose2& odometry);

    /// How far the robot may drive on before the heading's sigma passes the relocalising bound
    /// (infinity where there is none).
    double relocalise_reach_m() const;
    /// Before a door: the position has grown too uncertain to cross it without an image first.
    bool needs_door_image() const;
    double position_sigma_m() const { return since_anchor_.uncertainty().position_sigma_m(); }

    /// Into / from a mission's checkpoint (its estimate and uncertainty fields), at `odometry`.
    void save(MissionCheckpoint& c, const Pose2& odometry) const;
    void restore(const MissionCheckpoint& c, const Pose2& odometry);

private:
    CorrectionLimit limit_for(const Pose2& odometry, const OdometryTrack& since) const;

    LocalizerParams params_;
    OdometryNoise noise_;
    Eigen::Isometry3d T_robot_scanner_;
    double floor_z_m_;
    Pose2 anchor_{};               ///< the estimate at odometry_at_anchor_
    Pose2 odometry_at_anchor_{};
    OdometryTrack since_anchor_;  ///< the estimate's odometry since anchor_
    OdometryTrack since_image_;   ///< the odometry since the last image
    Pose2 odometry_at_image_{};   ///< the base's odometry when the last image was taken
};

/// The robot moved by `delta` (in its own frame, as its base's odometry counted it) after the
/// checkpoint `c` was taken, while the station was down: the estimate and the odometry since the
/// last image move on by it, and their uncertainty grows as for a turn towards it, the drive and
/// the turn to its heading with `noise`.
void move_checkpoint(MissionCheckpoint& c, const Pose2& delta, const OdometryNoise& noise);

/// The robot's planar pose from an image's pose (the scanner's mount removed, projected).
Pose2 robot_pose_from_scan(const Eigen::Isometry3d& T_map_scan, const RobotDescription& robot);

/// The height of the floor the robot stood on when it took the image at `T_map_scan` (the
/// scanner's mount below it): a session's floor from its first image.
double floor_z_from_scan(const Eigen::Isometry3d& T_map_scan, const RobotDescription& robot);

}  // namespace nbv
