// The simulated ROS robot's way to a navigation goal (drivers/ros/src/goal_follower.hpp), on its
// own: integrated as the base would move, it gets there by a turn, a straight drive and a turn,
// never turning and driving in the same tick, and backs up to a goal straight behind it.
#include <gtest/gtest.h>

#include <cmath>

#include "goal_follower.hpp"
#include "nbv/engine/math/angles.hpp"

namespace nbv {
namespace {

struct Drive {
    Pose2 at;
    int ticks = 0, mixed = 0, backward = 0;
};

/// Follows `goal` from `from` at 50 Hz until it arrives (or 60 s pass).
Drive follow(const Pose2& from, const Pose2& goal) {
    drivers::GoalFollower f(goal, {});
    Drive d{from};
    constexpr double dt = 0.02;
    for (; d.ticks < 3000; ++d.ticks) {
        const drivers::GoalCommand c = f.step(d.at, dt);
        if (c.arrived) break;
        d.mixed += c.v_mps != 0.0 && c.w_rad_s != 0.0;
        d.backward += c.v_mps < 0.0;
        d.at = d.at * Pose2{c.v_mps * dt, 0.0, c.w_rad_s * dt};
    }
    return d;
}

TEST(GoalFollower, ReachesAGoalByATurnADriveAndATurn) {
    const Pose2 goal{3.0, 1.0, deg_to_rad(-90.0)};
    const Drive d = follow({1.0, 2.0, 0.0}, goal);
    ASSERT_LT(d.ticks, 3000);
    EXPECT_LT((d.at.translation() - goal.translation()).norm(), 0.006);
    EXPECT_LT(std::abs(wrap_angle(d.at.yaw_rad - goal.yaw_rad)), 0.004);
    EXPECT_EQ(d.mixed, 0);
    EXPECT_EQ(d.backward, 0);
}

TEST(GoalFollower, BacksUpToAGoalStraightBehindFacingItsWay) {
    const Pose2 from{2.0, 2.0, deg_to_rad(30.0)};
    const Pose2 goal = from * Pose2{-0.8, 0.0, 0.0};
    const Drive d = follow(from, goal);
    ASSERT_LT(d.ticks, 3000);
    EXPECT_LT((d.at.translation() - goal.translation()).norm(), 0.006);
    EXPECT_GT(d.backward, 0);
    EXPECT_LT(std::abs(wrap_angle(d.at.yaw_rad - goal.yaw_rad)), 0.004);
}

TEST(GoalFollower, AGoalWhereTheRobotStandsIsATurnInPlace) {
    const Pose2 from{0.0, 0.0, 0.0}, goal{0.0, 0.0, deg_to_rad(120.0)};
    const Drive d = follow(from, goal);
    ASSERT_LT(d.ticks, 3000);
    EXPECT_LT(d.at.translation().norm(), 1e-9);
    EXPECT_LT(std::abs(wrap_angle(d.at.yaw_rad - goal.yaw_rad)), 0.004);
}

}  // namespace
}  // namespace nbv
