// The mission's estimate between registered images (Localizer): it follows the odometry from
// its anchor, its bounds on a registration grow with what was driven and shrink back when an
// image registers, a drive stops for an image before the heading passes the relocalising bound,
// and a checkpoint gives the same estimate and bounds back.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

#include "nbv/engine/exploration/localizer.hpp"

namespace nbv {
namespace {

constexpr double kFloorZ = 0.0;

Eigen::Isometry3d scan_pose(const RobotDescription& robot, const Pose2& robot_pose) {
    return robot_pose.to_isometry(kFloorZ) * robot.T_robot_scanner;
}

TEST(Localizer, FollowsTheOdometryFromWhereTheLastImageRegistered) {
    const RobotDescription robot;
    Localizer l({}, robot, kFloorZ, {1.0, 2.0, 0.0});
    EXPECT_NEAR(l.pose({2.0, 2.0, 0.0}).x_m, 2.0, 1e-12);  // the map's frame is the odometry's at first
    // An image at odometry (2, 2, 0) registered 0.3 m further in y and turned 10 deg: the
    // estimate moves there and the odometry's motion since is added in that frame.
    const Pose2 registered{2.0, 2.3, deg_to_rad(10.0)};
    l.anchor(scan_pose(robot, registered), {2.0, 2.0, 0.0});
    const Pose2 later = l.pose({3.0, 2.0, 0.0});
    EXPECT_NEAR(later.x_m, 2.0 + std::cos(deg_to_rad(10.0)), 1e-9);
    EXPECT_NEAR(later.y_m, 2.3 + std::sin(deg_to_rad(10.0)), 1e-9);
    EXPECT_NEAR(later.yaw_rad, deg_to_rad(10.0), 1e-9);
    const Pose2 back = robot_pose_from_scan(scan_pose(robot, registered), robot);
    EXPECT_NEAR(back.x_m, registered.x_m, 1e-12);
    EXPECT_NEAR(back.yaw_rad, registered.yaw_rad, 1e-12);
}

TEST(Localizer, ItsBoundsGrowWithTheDriveAndAnImageThatRegistersResetsThem) {
    const RobotDescription robot;
    Localizer l({}, robot, kFloorZ, {});
    const CorrectionLimit still = l.correction_limit({});
    EXPECT_NEAR(still.translation_m, l.params().correction_base_m, 1e-12);
    EXPECT_NEAR(still.tilt_rad, l.params().max_tilt_rad, 1e-12);
    l.drove(0.0, 6.0);
    l.turned(M_PI / 2);
    const CorrectionLimit driven = l.correction_limit({6.0, 0.0, M_PI / 2});
    // The larger of the linear bound and correction_sigmas of the propagated uncertainty.
    EXPECT_GE(driven.translation_m, l.params().correction_base_m + 6.0 * l.params().correction_per_m - 1e-12);
    EXPECT_GE(driven.translation_m, l.params().correction_base_m + l.params().correction_sigmas * l.position_sigma_m() - 1e-12);
    EXPECT_GT(driven.rotation_rad, still.rotation_rad);
    // Along the drive the odometry knows the distance (2%) far better than the side-slip that
    // its heading drift causes: the covariance says so, the norm bound cannot.
    EXPECT_LT(driven.planar_covariance(0, 0), driven.planar_covariance(1, 1));
    EXPECT_EQ(driven.max_planar_sigmas, l.params().correction_max_planar_sigmas);
    // An image that fails to register keeps what was accumulated; one that registers resets it.
    l.rebase(scan_pose(robot, {6.0, 0.1, M_PI / 2}), {6.0, 0.0, M_PI / 2});
    EXPECT_NEAR(l.correction_limit({6.0, 0.0, M_PI / 2}).translation_m, driven.translation_m, 1e-12);
    EXPECT_NEAR(l.pose({6.0, 0.0, M_PI / 2}).y_m, 0.1, 1e-9);
    l.anchor(scan_pose(robot, {6.0, 0.1, M_PI / 2}), {6.0, 0.0, M_PI / 2});
    EXPECT_NEAR(l.correction_limit({6.0, 0.0, M_PI / 2}).translation_m, l.params().correction_base_m, 1e-12);
    EXPECT_EQ(l.position_sigma_m(), 0.0);
    // A look back widens the first image's bound by the half turn's heading.
    const CorrectionLimit back = l.look_back_limit(driven);
    EXPECT_GT(back.rotation_rad, driven.rotation_rad);
    EXPECT_GT(back.planar_covariance(2, 2), driven.planar_covariance(2, 2));
    EXPECT_NEAR(back.translation_m, driven.translation_m, 1e-12);
}

TEST(Localizer, ADriveStopsBeforeTheHeadingPassesTheRelocalisingBound) {
    RobotDescription robot;
    robot.odometry.heading_sigma_rad_per_m = deg_to_rad(1.0);
    LocalizerParams params;
    params.relocalise_heading_sigma_rad = deg_to_rad(5.0);
    Localizer l(params, robot, kFloorZ, {});
    EXPECT_NEAR(l.relocalise_reach_m(), 5.0, 1e-9);  // 5 deg at 1 deg per metre
    EXPECT_FALSE(l.needs_door_image());
    l.drove(0.0, 3.0);
    EXPECT_NEAR(l.relocalise_reach_m(), 4.0, 1e-9);  // sqrt(5^2 - 3^2)
    EXPECT_TRUE(l.needs_door_image());               // 3 m leaves more than 5 cm
    l.drove(0.0, 4.0);
    EXPECT_NEAR(l.relocalise_reach_m(), params.relocalise_min_step_m, 1e-12);  // past it: the least step
    params.relocalise_heading_sigma_rad = 0.0;
    EXPECT_TRUE(std::isinf(Localizer(params, robot, kFloorZ, {}).relocalise_reach_m()));
}

TEST(Localizer, TheOdometryEdgeAndACheckpointRoundTrip) {
    const RobotDescription robot;
    Localizer l({}, robot, kFloorZ, {});
    l.image_taken({});
    l.drove(0.0, 2.0);
    const Eigen::Isometry3d T_map_from = scan_pose(robot, {});
    const OdometryMeasurement m = l.odometry_since_image(0, T_map_from, {2.0, 0.0, 0.0});
    EXPECT_EQ(m.from, 0);
    EXPECT_NEAR(m.T_from_to.translation().norm(), 2.0, 1e-9);  // the scanner moved with the robot
    // Information in every direction (the floor, tilt and height terms included).
    const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(m.information);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);

    MissionCheckpoint c;
    l.save(c, {2.0, 0.0, 0.0});
    // A resumed mission's base starts its odometry again somewhere else.
    Localizer r({}, robot, kFloorZ, {});
    r.restore(c, {-5.0, 1.0, 1.0});
    EXPECT_NEAR(r.pose({-5.0, 1.0, 1.0}).x_m, l.pose({2.0, 0.0, 0.0}).x_m, 1e-12);
    EXPECT_NEAR(r.correction_limit({-5.0, 1.0, 1.0}).translation_m, l.correction_limit({2.0, 0.0, 0.0}).translation_m, 1e-12);
    // The bound since the last image too: its distance and turn are kept with its covariance.
    EXPECT_NEAR(r.limit_since_image({-5.0, 1.0, 1.0}).translation_m, l.limit_since_image({2.0, 0.0, 0.0}).translation_m, 1e-12);
    EXPECT_NEAR(r.limit_since_image({-5.0, 1.0, 1.0}).rotation_rad, l.limit_since_image({2.0, 0.0, 0.0}).rotation_rad, 1e-12);
    const OdometryMeasurement again = r.odometry_since_image(0, T_map_from, {-5.0, 1.0, 1.0});
    EXPECT_NEAR((again.T_from_to.translation() - m.T_from_to.translation()).norm(), 0.0, 1e-9);
}

TEST(Localizer, ACheckpointMovedOnByTheBasesCountIsTheEstimateAfterThatMotion) {
    // The robot drove 2 m and was checkpointed; while the station was down its base counted a
    // turn of 90 deg and 1 m more. The moved checkpoint is what the Localizer would have had, had
    // it been told of that motion.
    const RobotDescription robot;
    Localizer l({}, robot, kFloorZ, {});
    l.image_taken({});
    l.drove(0.0, 2.0);
    MissionCheckpoint c;
    l.save(c, {2.0, 0.0, 0.0});
    const Pose2 delta{0.0, 1.0, deg_to_rad(90.0)};  // a turn to the left, then 1 m: in the robot's frame
    move_checkpoint(c, delta, robot.odometry);
    Localizer told = l;
    told.turned(deg_to_rad(90.0));
    told.drove(deg_to_rad(90.0), 1.0);
    const Pose2 now = Pose2{2.0, 0.0, 0.0} * Pose2{0.0, 0.0, deg_to_rad(90.0)} * Pose2{1.0, 0.0, 0.0};
    EXPECT_NEAR(c.estimate.x_m, 2.0, 1e-9);
    EXPECT_NEAR(c.estimate.y_m, 1.0, 1e-9);
    EXPECT_NEAR(c.estimate.yaw_rad, deg_to_rad(90.0), 1e-9);
    Localizer resumed({}, robot, kFloorZ, {});
    resumed.restore(c, now);
    EXPECT_NEAR((resumed.pose(now).translation() - told.pose(now).translation()).norm(), 0.0, 1e-9);
    EXPECT_NEAR(resumed.position_sigma_m(), told.position_sigma_m(), 1e-9);
    EXPECT_NEAR(resumed.correction_limit(now).translation_m, told.correction_limit(now).translation_m, 1e-9);
    EXPECT_NEAR(resumed.limit_since_image(now).rotation_rad, told.limit_since_image(now).rotation_rad, 1e-9);
    const Eigen::Isometry3d T_map_from = scan_pose(robot, {});
    const OdometryMeasurement a = resumed.odometry_since_image(0, T_map_from, now);
    const OdometryMeasurement b = told.odometry_since_image(0, T_map_from, now);
    EXPECT_TRUE(a.T_from_to.isApprox(b.T_from_to, 1e-9));
    EXPECT_TRUE(a.information.isApprox(b.information, 1e-6));
    // Standing still moves nothing.
    MissionCheckpoint still;
    l.save(still, {2.0, 0.0, 0.0});
    const Eigen::Matrix3d before = still.since_anchor.covariance;
    move_checkpoint(still, {}, robot.odometry);
    EXPECT_TRUE(still.since_anchor.covariance.isApprox(before));
    EXPECT_NEAR(still.estimate.x_m, 2.0, 1e-12);
}

TEST(Localizer, BadParametersAreRefusedByName) {
    const RobotDescription robot;
    const auto refused = [&](const std::string& name, auto change) {
        LocalizerParams p;
        change(p);
        try {
            Localizer l(p, robot, kFloorZ, {});
            ADD_FAILURE() << name << " out of range was accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    };
    refused("correction_sigmas", [](LocalizerParams& p) { p.correction_sigmas = -1.0; });
    refused("max_tilt_rad", [](LocalizerParams& p) { p.max_tilt_rad = 0.0; });
    refused("relocalise_min_step_m", [](LocalizerParams& p) { p.relocalise_min_step_m = 0.0; });
    refused("door_position_sigma_m", [](LocalizerParams& p) { p.door_position_sigma_m = -0.01; });
    refused("correction_max_planar_sigmas", [](LocalizerParams& p) { p.correction_max_planar_sigmas = -1.0; });
}

TEST(Localizer, TheBoundSinceTheLastImageCountsOnlyTheOdometrySinceThatImage) {
    const RobotDescription robot;
    // Six metres from the anchor, an image that does not register, then two metres more: the
    // bound from the anchor holds all eight; the one from that image, as if it had registered.
    Localizer l({}, robot, kFloorZ, {});
    l.drove(0.0, 6.0);
    l.rebase(scan_pose(robot, {6.0, 0.0, 0.0}), {6.0, 0.0, 0.0});
    l.image_taken({6.0, 0.0, 0.0});
    l.turned(M_PI / 2);
    l.drove(M_PI / 2, 2.0);
    const Pose2 now{6.0, 2.0, M_PI / 2};
    Localizer fresh({}, robot, kFloorZ, {});
    fresh.anchor(scan_pose(robot, {6.0, 0.0, 0.0}), {6.0, 0.0, 0.0});
    fresh.turned(M_PI / 2);
    fresh.drove(M_PI / 2, 2.0);
    const CorrectionLimit since_image = l.limit_since_image(now), as_anchored = fresh.correction_limit(now);
    EXPECT_NEAR(since_image.translation_m, as_anchored.translation_m, 1e-12);
    EXPECT_NEAR(since_image.rotation_rad, as_anchored.rotation_rad, 1e-12);
    EXPECT_TRUE(since_image.planar_covariance.isApprox(as_anchored.planar_covariance, 1e-12));
    const CorrectionLimit since_anchor = l.correction_limit(now);
    EXPECT_GT(since_anchor.translation_m, since_image.translation_m);
    EXPECT_GT(since_anchor.planar_covariance.trace(), since_image.planar_covariance.trace());
    // From where an image's own registration converged, the bounds' base parts.
    const CorrectionLimit hypothesis = l.hypothesis_limit();
    EXPECT_EQ(hypothesis.translation_m, l.params().correction_base_m);
    EXPECT_EQ(hypothesis.rotation_rad, l.params().correction_base_rad);
    EXPECT_EQ(hypothesis.max_planar_sigmas, 0.0);
}

}  // namespace
}  // namespace nbv
