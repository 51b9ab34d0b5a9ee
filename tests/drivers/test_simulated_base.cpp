#include <gtest/gtest.h>

#include <cmath>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

TEST(SimulatedBase, DrivesAsCommandedAndKeepsTheClock) {
    const WorldMesh room = testing::box_room();
    SimulatedRobot sim(room, {1.5, 2.5, 0}, RobotDescription{});
    const MotionResult moved = sim.base().translate(1.5);
    ASSERT_TRUE(moved.completed) << moved.reason;
    EXPECT_NEAR(moved.duration_s, 1.0, 1e-12);  // 1.5 m at 1.5 m/s
    EXPECT_NEAR(sim.true_pose().x_m, 3.0, 1e-12);
    const MotionResult turned = sim.base().rotate(deg_to_rad(90));
    EXPECT_TRUE(turned.completed);
    EXPECT_NEAR(turned.duration_s, std::numbers::pi / 2, 1e-12);  // at 1 rad/s
    EXPECT_NEAR(sim.base().time_s(), 1.0 + std::numbers::pi / 2, 1e-12);
    EXPECT_NEAR(sim.true_pose().yaw_rad, std::numbers::pi / 2, 1e-12);
}

TEST(SimulatedBase, StopsAtContact) {
    const WorldMesh room = testing::box_room();
    SimulatedRobot sim(room, {3, 2.5, 0}, RobotDescription{});
    const MotionResult result = sim.base().translate(3.0);  // the east wall is 3 m ahead
    EXPECT_FALSE(result.completed);
    EXPECT_NE(result.reason.find("obstacle"), std::string::npos) << result.reason;
    // It drove up to about its footprint's radius (0.4 m) from the wall: the last 1 cm check
    // that the collision map (itself a grid) found clear.
    EXPECT_NEAR(sim.true_pose().x_m, 5.6, 0.02);
    EXPECT_NEAR(result.moved_m, sim.true_pose().x_m - 3.0, 1e-9);
    EXPECT_NEAR(result.blocked_after_m, result.moved_m + 0.01, 1e-3);
    EXPECT_NEAR(result.contact_bearing_rad, 0.0, 0.05);  // the wall is straight ahead
    EXPECT_NEAR(sim.base().odometry().x_m, sim.true_pose().x_m, 0.2);
    EXPECT_GT(sim.base().time_s(), 0.0);
    // Turning in place is always free; back off, and on again is refused at once.
    EXPECT_TRUE(sim.base().translate(-0.5).completed);
    EXPECT_FALSE(sim.base().translate(1.0).completed);
    // Along the north wall (y = 5) at 0.45 m from it, turned 30 deg towards it: the contact is
    // to the left, a right angle off the wall's normal less the heading.
    SimulatedRobot along(room, {1.0, 4.5, deg_to_rad(30)}, RobotDescription{});
    const MotionResult grazing = along.base().translate(2.0);
    ASSERT_FALSE(grazing.completed);
    EXPECT_NEAR(grazing.contact_bearing_rad, deg_to_rad(60), deg_to_rad(10));
}

TEST(SimulatedBase, RefusesMotionIntoObstaclesWithoutMovingWhereConfigured) {
    const WorldMesh room = testing::box_room();
    SimulationConfig config;
    config.base.stops_at_contact = false;
    SimulatedRobot sim(room, {3, 2.5, 0}, RobotDescription{}, config);
    const Pose2 before = sim.true_pose();
    const Pose2 odometry_before = sim.base().odometry();
    const MotionResult result = sim.base().translate(3.0);  // the east wall is 3 m ahead
    EXPECT_FALSE(result.completed);
    EXPECT_NE(result.reason.find("obstacle"), std::string::npos) << result.reason;
    EXPECT_EQ(sim.true_pose().x_m, before.x_m);
    EXPECT_EQ(sim.base().odometry().x_m, odometry_before.x_m);
    EXPECT_DOUBLE_EQ(sim.base().time_s(), 0.0);
    // Up to the robot's radius from the wall is fine.
    EXPECT_TRUE(sim.base().translate(2.55).completed);
}

TEST(SimulatedBase, OdometryDriftMatchesItsConfiguration) {
    const WorldMesh room = testing::box_room(12, 6);
    double sum_sq_distance = 0, sum_sq_heading = 0;
    const int runs = 400;
    for (int seed = 1; seed <= runs; ++seed) {
        SimulationConfig config;
        config.seed = seed;
        SimulatedRobot sim(room, {1, 3, 0}, RobotDescription{}, config);
        ASSERT_TRUE(sim.base().translate(10.0).completed);
        const Pose2 odo = sim.base().odometry();
        const double distance_error = std::hypot(odo.x_m - 1, odo.y_m - 3) - 10.0;
        sum_sq_distance += distance_error * distance_error;
        sum_sq_heading += odo.yaw_rad * odo.yaw_rad;
        EXPECT_NEAR(sim.true_pose().x_m, 11.0, 1e-9);  // the truth is not disturbed
    }
    const double distance_sigma = std::sqrt(sum_sq_distance / runs);   // expect 2% of 10 m
    const double heading_sigma = std::sqrt(sum_sq_heading / runs);     // expect 1 deg/m * 10 m
    EXPECT_NEAR(distance_sigma, 0.2, 0.03);
    EXPECT_NEAR(rad_to_deg(heading_sigma), 10.0, 1.5);
}

TEST(SimulatedBase, SameSeedSameOdometry) {
    const WorldMesh room = testing::box_room();
    SimulatedRobot a(room, {1, 2.5, 0}, RobotDescription{});
    SimulatedRobot b(room, {1, 2.5, 0}, RobotDescription{});
    for (SimulatedRobot* s : {&a, &b}) {
        s->base().translate(2.0);
        s->base().rotate(1.0);
        s->base().translate(0.5);
    }
    EXPECT_EQ(a.base().odometry().x_m, b.base().odometry().x_m);
    EXPECT_EQ(a.base().odometry().yaw_rad, b.base().odometry().yaw_rad);
}

}  // namespace
}  // namespace nbv::drivers
