// The RoSi from tf (drivers/ros/src/rosi_frames.hpp), on its own: the laser frame of a RoSi turned
// by beta on the default mount gives back the robot's scanner mount and beta, whatever the turn
// and wherever the unit sits; a tilting unit's laser (its middle beam off the axis) is refused.
#include <gtest/gtest.h>

#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/robot_description.hpp"
#include "rosi_frames.hpp"

namespace nbv {
namespace {

/// The LaserScan frame on the unit turned by beta: x the middle beam (the axis, z), -y the first value.
Eigen::Isometry3d laser_at(const Eigen::Isometry3d& T_base_scanner, double beta_rad) {
    Eigen::Isometry3d L = Eigen::Isometry3d::Identity();
    L.linear().col(0) = Eigen::Vector3d::UnitZ();
    L.linear().col(1) = -Eigen::Vector3d::UnitX();
    L.linear().col(2) = -Eigen::Vector3d::UnitY();
    return T_base_scanner * Eigen::AngleAxisd(beta_rad, Eigen::Vector3d::UnitZ()) * L;
}

TEST(RosiFrames, TheLaserFrameGivesTheMountAndTheTurn) {
    Eigen::Isometry3d mount = RobotDescription{}.T_robot_scanner;
    mount.translation() = Eigen::Vector3d(0.1, -0.05, 0.9);
    for (const double beta_deg : {0.0, 37.0, 90.0, 179.0, -120.0}) {
        const Eigen::Isometry3d laser = laser_at(mount, deg_to_rad(beta_deg));
        const std::optional<Eigen::Isometry3d> S = drivers::rosi_scanner_frame(laser);
        ASSERT_TRUE(S);
        EXPECT_TRUE(S->isApprox(mount, 1e-9)) << beta_deg << "\n" << S->matrix();
        const std::optional<double> beta = drivers::rosi_axis_angle(*S, laser);
        ASSERT_TRUE(beta);
        EXPECT_NEAR(rad_to_deg(wrap_angle(*beta - deg_to_rad(beta_deg))), 0.0, 1e-9);
    }
}

TEST(RosiFrames, ATiltingUnitsLaserIsNoRosi) {
    const Eigen::Isometry3d mount = RobotDescription{}.T_robot_scanner;
    const Eigen::Isometry3d S = *drivers::rosi_scanner_frame(laser_at(mount, 0.0));
    // Tilted 10 deg about the scanner's y: the middle beam leaves the axis.
    const Eigen::Isometry3d tilted = mount * Eigen::AngleAxisd(deg_to_rad(10.0), Eigen::Vector3d::UnitY()) * mount.inverse() *
                                     laser_at(mount, 0.0);
    EXPECT_FALSE(drivers::rosi_axis_angle(S, tilted).has_value());
    // A laser looking straight up has no "up" across its axis.
    Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
    up.linear() = Eigen::AngleAxisd(-0.5 * M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
    EXPECT_FALSE(drivers::rosi_scanner_frame(up).has_value());
}

}  // namespace
}  // namespace nbv
