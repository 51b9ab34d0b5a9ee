#include <gtest/gtest.h>

#include <cmath>

#include "nbv/drivers/sim/obstacle_map.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

TEST(SimulatedBase, DrivesAsCommandedAndKeepsTheClock) {
    const WorldMesh room = testing::box_room();
    SimulatedRobot sim(room, {1.5, 2.5, 0}, RobotDescription{});
    const MotionResult moved = sim.base().translate(1.5);
    ASSERT_TRUE(moved.completed) << moved.reason;
    EXPECT_NEAR(moved.duration_s, 1.0, 1e-12);  // 1.5 m at SimulationConfig's 1.5 m/s
    EXPECT_NEAR(sim.true_pose().x_m, 3.0, 1e-12);
    const MotionResult turned = sim.base().rotate(deg_to_rad(90));
    EXPECT_TRUE(turned.completed);
    EXPECT_NEAR(turned.duration_s, std::numbers::pi / 2, 1e-12);  // at 1 rad/s
    EXPECT_NEAR(sim.base().time_s(), 1.0 + std::numbers::pi / 2, 1e-12);
    EXPECT_NEAR(sim.true_pose().yaw_rad, std::numbers::pi / 2, 1e-12);
}

// These tests lay their geometry out around the paper's 0.8 m platform (rosete-0.8m.yaml).
TEST(SimulatedBase, StopsAtContact) {
    const WorldMesh room = testing::box_room();
    SimulatedRobot sim(room, {3, 2.5, 0}, testing::rosete_robot());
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
    SimulatedRobot along(room, {1.0, 4.5, deg_to_rad(30)}, testing::rosete_robot());
    const MotionResult grazing = along.base().translate(2.0);
    ASSERT_FALSE(grazing.completed);
    EXPECT_NEAR(grazing.contact_bearing_rad, deg_to_rad(60), deg_to_rad(10));
}

// A wall 0.5 m thick at x in [5, 5.5] with a door 0.84 m wide around y = 2: 2 cm to spare on
// each side of the 0.8 m footprint.
WorldMesh narrow_door() {
    WorldMesh world = testing::box_room(10.0f, 4.0f, 2.6f);
    world.add_box({5.0f, 0.0f, 0.0f}, {5.5f, 1.58f, 2.6f}, 4, 1.0f);
    world.add_box({5.0f, 2.42f, 0.0f}, {5.5f, 4.0f, 2.6f}, 4, 1.0f);
    return world;
}

// Where a 1 cm step is blocked, the obstacle touched lies ahead: a step away from an obstacle
// never comes closer to it. With the clearance read from the distance transform's cells (the
// distance from the cell's centre, clearance_m) 390 of 3554 blocked steps in a door's mouth
// were blocked by an obstacle behind them, and a robot wedged there was refused the same step
// 49 times.
TEST(SimulatedBase, AStepIsBlockedOnlyByAnObstacleAhead) {
    const RobotDescription robot = testing::rosete_robot();
    const ObstacleMap map(narrow_door(), robot.height_m);
    const double radius = robot.footprint_radius_m, step = 0.01;
    int blocked = 0, behind = 0;
    for (double x = 4.55; x < 5.95; x += 0.0093) {
        for (double y = 1.94; y < 2.06; y += 0.0047) {
            const Eigen::Vector2d from(x, y);
            if (map.exact_clearance_m(from) < radius) continue;
            for (int k = 0; k < 24; ++k) {
                const Eigen::Vector2d heading(std::cos(k * M_PI / 12), std::sin(k * M_PI / 12));
                const Eigen::Vector2d to = from + step * heading;
                if (map.exact_clearance_m(to) >= radius) continue;
                ++blocked;
                const std::optional<Eigen::Vector2d> touched = map.nearest_obstacle(to, radius);
                behind += !touched || heading.dot(*touched - from) <= 0.0;
            }
        }
    }
    EXPECT_GT(blocked, 1000);
    EXPECT_EQ(behind, 0) << "of " << blocked << " blocked steps";
}

// In such a door, the contact reported is the jamb the footprint touched.
TEST(SimulatedBase, InANarrowDoorTheContactIsTheJambTouched) {
    const WorldMesh world = narrow_door();
    for (const double yaw_deg : {1.5, -1.5, 3.0, -3.0}) {
        SimulatedRobot sim(world, {4.0, 2.0, deg_to_rad(yaw_deg)}, testing::rosete_robot());
        const MotionResult result = sim.base().translate(3.0);
        ASSERT_FALSE(result.completed) << yaw_deg;
        // Heading a little to the left (north) touches the north jamb: a contact on the left.
        const double side = yaw_deg > 0 ? 1.0 : -1.0;
        EXPECT_GT(side * result.contact_bearing_rad, deg_to_rad(20))
            << yaw_deg << " deg: bearing " << rad_to_deg(result.contact_bearing_rad);
        EXPECT_LT(side * result.contact_bearing_rad, deg_to_rad(120)) << yaw_deg;
    }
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
