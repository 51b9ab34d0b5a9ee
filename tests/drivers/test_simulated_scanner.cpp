#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

// Distance from a world point to the nearest face of the box room [0,6] x [0,5] x [0,2.6].
double box_room_distance(const Eigen::Vector3d& p) {
    return std::min({std::abs(p.x()), std::abs(p.x() - 6.0), std::abs(p.y()), std::abs(p.y() - 5.0),
                     std::abs(p.z()), std::abs(p.z() - 2.6)});
}

TEST(SimulatedScanner, BoxRoomPointsLieOnTheWallsWithinThreeSigma) {
    const WorldMesh room = testing::box_room();
    const RobotDescription robot;
    const Pose2 pose{2.5, 2.0, deg_to_rad(30)};
    SimulatedRobot sim(room, pose, robot);
    DepthImage image = sim.scanner().acquire().image;
    EXPECT_EQ(image.size(), 64800);
    EXPECT_EQ(image.count(PointStatus::NoReturn), 0);  // a closed room under 8 m
    mark_invalid_points(image, robot);
    const Eigen::Isometry3d T_world_scanner = pose.to_isometry() * robot.T_robot_scanner;
    int valid = 0, within = 0;
    for (int i = 0; i < image.size(); ++i) {
        if (!image.valid(i)) continue;
        ++valid;
        within += box_room_distance(T_world_scanner * image.point(i).cast<double>()) < 0.03;
    }
    EXPECT_GT(valid, 50000);
    EXPECT_GE(within, 0.99 * valid) << within << " of " << valid;
}

TEST(SimulatedScanner, BeamsBeyondTheRangeAreUnreflected) {
    const WorldMesh hall = testing::box_room(30, 30, 2.6);
    SimulatedRobot sim(hall, {15, 15, 0}, RobotDescription{});
    const DepthImage image = sim.scanner().acquire().image;
    EXPECT_GT(image.count(PointStatus::NoReturn), 1000);
    for (int i = 0; i < image.size(); ++i) {
        if (image.valid(i)) {
            ASSERT_LT(image.range_m[i], 8.0 + 0.1);
        }
    }
}

TEST(SimulatedScanner, SameSeedSameImageOtherSeedOtherNoise) {
    const WorldMesh room = testing::box_room();
    SimulationConfig config;
    config.seed = 9;
    SimulatedRobot a(room, {3, 2, 0}, RobotDescription{}, config);
    SimulatedRobot b(room, {3, 2, 0}, RobotDescription{}, config);
    config.seed = 10;
    SimulatedRobot c(room, {3, 2, 0}, RobotDescription{}, config);
    const DepthImage ia = a.scanner().acquire().image, ib = b.scanner().acquire().image, ic = c.scanner().acquire().image;
    EXPECT_EQ(ia.range_m, ib.range_m);
    EXPECT_EQ(ia.remission, ib.remission);
    EXPECT_NE(ia.range_m, ic.range_m);
    // A second image from the same place has fresh noise.
    EXPECT_NE(a.scanner().acquire().image.range_m, ia.range_m);
}

TEST(SimulatedScanner, TheRobotSeesItsOwnBodyAndTheFilterRemovesIt) {
    const WorldMesh room = testing::box_room();
    const RobotDescription robot;
    SimulatedRobot sim(room, {3, 2.5, 0}, robot);
    DepthImage image = sim.scanner().acquire().image;
    const Eigen::Isometry3d T_robot_scanner = robot.T_robot_scanner;
    int raw_on_body = 0;
    for (int i = 0; i < image.size(); ++i) {
        if (!image.valid(i)) continue;
        const Eigen::Vector3d p = T_robot_scanner * image.point(i).cast<double>();
        for (const auto& box : robot.body_robot) raw_on_body += box.contains(p, 0.03);
    }
    EXPECT_GT(raw_on_body, 500);
    const auto counts = mark_invalid_points(image, robot);
    EXPECT_GE(counts.robot_body, raw_on_body);
}

TEST(SimulatedScanner, MixedReturnsAtDepthEdgesAreDetectedFromTheImage) {
    WorldMesh room = testing::box_room();
    room.materials.push_back({"pillar", {0.5f, 0.5f, 0.5f}, {}, {}});
    // Pillars in front of the walls make many depth edges.
    for (float x : {3.8f, 4.6f}) room.add_box({x, 1.5f, 0}, {x + 0.2f, 1.7f, 2.6f}, 6, 1.0f);
    room.add_box({4.0f, 3.4f, 0}, {4.3f, 3.7f, 2.6f}, 6, 1.0f);
    const RobotDescription robot;
    SimulatedRobot sim(room, {2.0, 2.5, 0}, robot);
    DepthImage image = sim.scanner().acquire().image;
    const auto& truth = sim.last_mixed_truth();
    mark_invalid_points(image, robot);
    int mixed = 0, detected = 0, false_alarms = 0, valid_surface = 0;
    for (int i = 0; i < image.size(); ++i) {
        if (truth[i] == 2) continue;  // blended into a range close to one surface
        if (truth[i] == 1) {
            ++mixed;
            detected += image.status[i] == PointStatus::MixedReturn;
        } else if (image.status[i] == PointStatus::MixedReturn) {
            ++false_alarms;
        } else if (image.valid(i)) {
            ++valid_surface;
        }
    }
    ASSERT_GT(mixed, 100);
    std::printf("mixed returns: %d of %d detected, %d false alarms among %d surface points\n",
                detected, mixed, false_alarms, valid_surface);
    // Measured: 83% found, 0.3% false alarms (docs/ACQUISITION.md); the misses are not analysed
    // yet.
    EXPECT_GE(detected, 0.8 * mixed) << detected << " of " << mixed;
    EXPECT_LE(false_alarms, 0.005 * valid_surface);
}

TEST(SimulatedScanner, HundredDegreeConeGivesFewerBeams) {
    const WorldMesh room = testing::box_room();
    SimulationConfig config;
    config.scanner.geometry.cone_rad = deg_to_rad(100);
    SimulatedRobot sim(room, {3, 2.5, 0}, RobotDescription{}, config);
    EXPECT_EQ(sim.scanner().acquire().image.size(), 180 * 200);
}

TEST(SimulatedScanner, EachImageAdvancesTheClockByItsDuration) {
    const WorldMesh room = testing::box_room();
    SimulatedRobot sim(room, {3, 2.5, 0}, RobotDescription{});
    const DepthImage first = sim.scanner().acquire().image;
    const DepthImage second = sim.scanner().acquire().image;
    EXPECT_DOUBLE_EQ(first.stamp_s, 10.0);
    EXPECT_DOUBLE_EQ(second.stamp_s, 20.0);
    EXPECT_DOUBLE_EQ(sim.base().time_s(), 20.0);
}

TEST(SimulatedRobot, RejectsStartPosesInWallsOrOutsideAndBadConfigs) {
    const WorldMesh room = testing::box_room();
    EXPECT_THROW(SimulatedRobot(room, {0.1, 2.5, 0}, RobotDescription{}), std::invalid_argument);
    EXPECT_THROW(SimulatedRobot(room, {-3, 2.5, 0}, RobotDescription{}), std::invalid_argument);
    SimulationConfig fast;
    fast.base.max_speed_mps = 2.0;
    EXPECT_THROW(SimulatedRobot(room, {3, 2.5, 0}, RobotDescription{}, fast), std::invalid_argument);
}

}  // namespace
}  // namespace nbv::drivers
