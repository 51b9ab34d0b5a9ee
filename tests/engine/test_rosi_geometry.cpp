#include <gtest/gtest.h>

#include <cmath>

#include "nbv/engine/acquisition/depth_image.hpp"
#include "nbv/engine/robot_description.hpp"

namespace nbv {
namespace {

TEST(RosiGeometry, PaperFormulaAgainstHandComputedPoints) {
    // x = cos(b) cos(a) d, y = sin(b) cos(a) d, z = sin(a) d
    const auto p1 = rosi_point(deg_to_rad(90), deg_to_rad(37), 2.0);  // optical axis
    EXPECT_NEAR(p1.x(), 0.0, 1e-12);
    EXPECT_NEAR(p1.y(), 0.0, 1e-12);
    EXPECT_NEAR(p1.z(), 2.0, 1e-12);
    const auto p2 = rosi_point(0.0, 0.0, 3.0);
    EXPECT_TRUE(p2.isApprox(Eigen::Vector3d(3, 0, 0)));
    const auto p3 = rosi_point(0.0, deg_to_rad(90), 1.5);
    EXPECT_NEAR(p3.x(), 0.0, 1e-12);
    EXPECT_NEAR(p3.y(), 1.5, 1e-12);
    // alpha 30, beta 60, d 4: (cos60 cos30 4, sin60 cos30 4, sin30 4) = (1.7320508, 3, 2)
    const auto p4 = rosi_point(deg_to_rad(30), deg_to_rad(60), 4.0);
    EXPECT_NEAR(p4.x(), std::sqrt(3.0), 1e-12);
    EXPECT_NEAR(p4.y(), 3.0, 1e-12);
    EXPECT_NEAR(p4.z(), 2.0, 1e-12);
    EXPECT_NEAR(p4.norm(), 4.0, 1e-12);
}

TEST(RosiGeometry, DefaultImageHas64800PointsAtHalfDegree) {
    const RosiGeometry g;
    EXPECT_EQ(g.points_per_line(), 360);
    EXPECT_EQ(g.lines(), 180);
    EXPECT_EQ(g.size(), 64800);
    EXPECT_NEAR(g.alpha_rad(1) - g.alpha_rad(0), deg_to_rad(0.5), 1e-12);
    // The cone is centred on the optical axis.
    EXPECT_NEAR(g.alpha_rad(0) + g.alpha_rad(359), deg_to_rad(180), 1e-12);
}

TEST(RosiGeometry, HundredDegreeConeStaysWithin50DegreesOfTheAxis) {
    RosiGeometry g;
    g.cone_rad = deg_to_rad(100);
    EXPECT_EQ(g.points_per_line(), 200);
    const DepthImage image = DepthImage::empty(g);
    for (int i = 0; i < image.size(); ++i) {
        const Eigen::Vector3d dir = rosi_direction(image.alpha_rad[i], image.beta_rad[i]);
        ASSERT_LE(std::acos(dir.z()), deg_to_rad(50) + 1e-6);
    }
}

TEST(DepthImage, PointUsesTheCellsAnglesAndRange) {
    DepthImage image = DepthImage::empty(RosiGeometry{});
    const int i = image.index(10, 20);
    image.range_m[i] = 2.5f;
    image.status[i] = PointStatus::Valid;
    const Eigen::Vector3d expected = rosi_point(image.alpha_rad[i], image.beta_rad[i], 2.5);
    EXPECT_TRUE(image.point(i).cast<double>().isApprox(expected, 1e-6));
    EXPECT_EQ(image.count(PointStatus::Valid), 1);
    EXPECT_EQ(image.count(PointStatus::NoReturn), image.size() - 1);
}

TEST(RobotDescription, MountsAreRightHandedRotations) {
    EXPECT_NEAR(scanner_axes_in_robot().determinant(), 1.0, 1e-12);
    EXPECT_NEAR(camera_axes_in_scanner().determinant(), 1.0, 1e-12);
    const RobotDescription robot;
    // The optical axis points forward; the camera looks the same way.
    const Eigen::Vector3d axis = robot.T_robot_scanner.linear() * Eigen::Vector3d::UnitZ();
    EXPECT_TRUE(axis.isApprox(Eigen::Vector3d::UnitX()));
    const Eigen::Vector3d camera_z =
        (robot.T_robot_scanner * robot.T_scanner_camera).linear() * Eigen::Vector3d::UnitZ();
    EXPECT_TRUE(camera_z.isApprox(Eigen::Vector3d::UnitX()));
}

}  // namespace
}  // namespace nbv
