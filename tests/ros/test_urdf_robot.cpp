// The robot's body from its URDF (robot_description), and the simulated robot's URDF back.
#include "nbv/drivers/ros/urdf_robot.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "test_worlds.hpp"

namespace nbv {
namespace {

// A base_footprint on the floor, base_link 0.1 m above it with a 0.6 x 0.4 x 0.3 m box, two
// wheels (cylinders across y), a laser in a small cylinder on a mast, a camera as a mesh.
constexpr const char* kUrdf = R"(<?xml version="1.0"?>
<robot name="test-base">
  <link name="base_footprint"/>
  <link name="base_link">
    <collision><origin xyz="0 0 0.15"/><geometry><box size="0.6 0.4 0.3"/></geometry></collision>
  </link>
  <joint name="base_joint" type="fixed"><parent link="base_footprint"/><child link="base_link"/><origin xyz="0 0 0.1"/></joint>
  <link name="left_wheel"><collision><geometry><cylinder radius="0.1" length="0.05"/></geometry></collision></link>
  <joint name="left_wheel_joint" type="continuous"><parent link="base_link"/><child link="left_wheel"/>
    <origin xyz="0 0.22 0" rpy="1.5707963 0 0"/><axis xyz="0 0 1"/></joint>
  <link name="right_wheel"><collision><geometry><cylinder radius="0.1" length="0.05"/></geometry></collision></link>
  <joint name="right_wheel_joint" type="continuous"><parent link="base_link"/><child link="right_wheel"/>
    <origin xyz="0 -0.22 0" rpy="1.5707963 0 0"/><axis xyz="0 0 1"/></joint>
  <link name="laser"><collision><geometry><cylinder radius="0.05" length="0.07"/></geometry></collision></link>
  <joint name="laser_joint" type="fixed"><parent link="base_link"/><child link="laser"/><origin xyz="0.2 0 0.4"/></joint>
  <link name="camera"><collision><geometry><mesh filename="package://test/camera.stl"/></geometry></collision></link>
  <joint name="camera_joint" type="fixed"><parent link="laser"/><child link="camera"/><origin xyz="0 0 0.1"/></joint>
</robot>
)";

TEST(UrdfRobot, TheBodyFootprintAndHeightComeFromTheCollisions) {
    const drivers::UrdfBody body = drivers::read_urdf_body(kUrdf, "base_footprint");
    EXPECT_EQ(body.name, "test-base");
    ASSERT_EQ(body.collisions_robot.size(), 4u);
    EXPECT_EQ(body.mesh_links, std::vector<std::string>{"camera"});
    RobotDescription robot;
    robot.T_robot_scanner.translation() = Eigen::Vector3d(0.2, 0.0, 0.5);  // the laser's origin
    drivers::apply_urdf_body(body, robot);
    EXPECT_EQ(robot.name, "test-base");
    // The box's corners are the farthest; the wheels reach out beside it (0.22 + 0.025 m).
    EXPECT_NEAR(robot.footprint_radius_m, std::hypot(0.3, 0.2), 1e-9);
    double widest_m = 0.0;
    for (const Eigen::Vector2d& c : robot.footprint_polygon_m) widest_m = std::max(widest_m, std::abs(c.y()));
    EXPECT_NEAR(widest_m, 0.245, 1e-6);
    EXPECT_NEAR(robot.height_m, 0.535, 1e-6);  // the laser's cylinder, 0.07 m tall about the laser
    // The laser's own cylinder holds the scanner: not body. The box, 0.1 m up, and the wheels are.
    ASSERT_EQ(robot.body_robot.size(), 3u);
    bool box_found = false;
    for (const AxisBox& b : robot.body_robot) {
        if ((b.min - Eigen::Vector3d(-0.3, -0.2, 0.1)).norm() < 1e-9 && (b.max - Eigen::Vector3d(0.3, 0.2, 0.4)).norm() < 1e-9) {
            box_found = true;
        }
    }
    EXPECT_TRUE(box_found);
    // In base_link instead, everything lies 0.1 m lower.
    RobotDescription in_link;
    in_link.T_robot_scanner.translation() = Eigen::Vector3d(0.2, 0.0, 0.4);
    drivers::apply_urdf_body(drivers::read_urdf_body(kUrdf, "base_link"), in_link);
    EXPECT_NEAR(in_link.height_m, 0.435, 1e-6);
}

TEST(UrdfRobot, TheSimulatedRobotsUrdfGivesItsBodyBack) {
    const RobotDescription rosete = testing::rosete_robot();
    const std::string urdf = drivers::robot_urdf(rosete, {}, Eigen::Isometry3d::Identity());
    RobotDescription robot;
    robot.T_robot_scanner = rosete.T_robot_scanner;  // as tf gives it
    drivers::apply_urdf_body(drivers::read_urdf_body(urdf, "base_link"), robot);
    EXPECT_EQ(robot.name, rosete.name);
    EXPECT_NEAR(robot.footprint_radius_m, rosete.footprint_radius_m, 1e-6);
    EXPECT_EQ(robot.footprint_polygon_m.size(), 32u);
    EXPECT_NEAR(robot.height_m, rosete.height_m, 1e-6);
    ASSERT_EQ(robot.body_robot.size(), rosete.body_robot.size());
    for (std::size_t i = 0; i < robot.body_robot.size(); ++i) {
        EXPECT_LT((robot.body_robot[i].min - rosete.body_robot[i].min).norm(), 1e-6) << i;
        EXPECT_LT((robot.body_robot[i].max - rosete.body_robot[i].max).norm(), 1e-6) << i;
    }
}

TEST(UrdfRobot, WhatCannotBeReadIsNamed) {
    const auto message = [](const std::string& urdf, const std::string& base) {
        try {
            RobotDescription robot;
            drivers::apply_urdf_body(drivers::read_urdf_body(urdf, base), robot);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("not xml at all", "base_link").find("not a URDF"), std::string::npos);
    EXPECT_NE(message(kUrdf, "base").find("no link 'base'"), std::string::npos);
    const std::string mesh_only = R"(<robot name="m"><link name="base_link"><collision><geometry>
        <mesh filename="package://m/base.stl"/></geometry></collision></link></robot>)";
    EXPECT_NE(message(mesh_only, "base_link").find("meshes are not counted"), std::string::npos);
    const std::string aside = R"(<robot name="a"><link name="base_link"><collision><origin xyz="2.5 0 0.2"/>
        <geometry><box size="1 1 0.4"/></geometry></collision></link></robot>)";
    EXPECT_NE(message(aside, "base_link").find("beside the robot's origin"), std::string::npos);
    const std::string tiny = R"(<robot name="t"><link name="base_link"><collision>
        <geometry><sphere radius="0.05"/></geometry></collision></link></robot>)";
    EXPECT_NE(message(tiny, "base_link").find("less than 0.1 m"), std::string::npos);
}

}  // namespace
}  // namespace nbv
