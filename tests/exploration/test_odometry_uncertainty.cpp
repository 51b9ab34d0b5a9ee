// The odometry's propagated uncertainty against the simulated base it models: the spread of the
// base's odometry error over many seeds along one path, and the analytic case of one straight
// drive (sideways error ~ half the heading drift times the distance, so quadratic in it).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "nbv/engine/exploration/odometry_uncertainty.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

TEST(OdometryUncertainty, OneStraightDriveGrowsSidewaysWithTheSquareOfTheDistance) {
    const OdometryNoise noise;
    OdometryUncertainty u(noise);
    u.translate(0.0, 16.0);
    const Eigen::Matrix3d& P = u.covariance();
    EXPECT_NEAR(std::sqrt(P(0, 0)), noise.distance_sigma_per_m * 16.0, 1e-12);
    EXPECT_NEAR(std::sqrt(P(1, 1)), 0.5 * noise.heading_sigma_rad_per_m * 16.0 * 16.0, 1e-12);
    EXPECT_NEAR(u.heading_sigma_rad(), noise.heading_sigma_rad_per_m * 16.0, 1e-12);
    EXPECT_NEAR(u.position_sigma_m(), std::sqrt(P(1, 1)), 1e-12);
    u.reset();
    EXPECT_EQ(u.position_sigma_m(), 0.0);
    EXPECT_THROW(u.translate(0.0, -1.0), std::invalid_argument);
    EXPECT_THROW(OdometryUncertainty(OdometryNoise{-0.1, 0.0, 0.0}), std::invalid_argument);
}

TEST(OdometryUncertainty, MatchesTheSimulatedBasesSpreadAlongAPath) {
    const drivers::WorldMesh room = testing::box_room(12.0f, 5.0f);
    // East 6 m, a quarter turn north and 1.5 m, a quarter turn east and 3 m.
    const std::vector<std::pair<double, double>> path = {{0.0, 6.0}, {M_PI / 2, 1.5}, {0.0, 3.0}};
    OdometryUncertainty predicted;
    double heading = 0.0;
    for (const auto& [to, distance] : path) {
        predicted.rotate(to - heading);
        heading = to;
        predicted.translate(heading, distance);
    }
    const int runs = 300;
    Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
    for (int seed = 1; seed <= runs; ++seed) {
        drivers::SimulationConfig config;
        config.seed = static_cast<std::uint64_t>(seed);
        drivers::SimulatedRobot sim(room, {1.0, 1.5, 0.0}, RobotDescription{}, config);
        double yaw = 0.0;
        for (const auto& [to, distance] : path) {
            if (to != yaw) {
                ASSERT_TRUE(sim.base().rotate(to - yaw).completed);
            }
            yaw = to;
            const MotionResult moved = sim.base().translate(distance);
            ASSERT_TRUE(moved.completed) << moved.reason;
        }
        const Pose2 odometry = sim.base().odometry(), truth = sim.true_pose();
        const Eigen::Vector3d e(odometry.x_m - truth.x_m, odometry.y_m - truth.y_m,
                                wrap_angle(odometry.yaw_rad - truth.yaw_rad));
        sample += e * e.transpose() / runs;
    }
    const Eigen::Matrix3d& P = predicted.covariance();
    for (int k = 0; k < 3; ++k) {
        SCOPED_TRACE("component " + std::to_string(k));
        EXPECT_NEAR(std::sqrt(sample(k, k)), std::sqrt(P(k, k)), 0.15 * std::sqrt(P(k, k)));
    }
}

TEST(OdometryUncertainty, AMissionRefusesANegativeNumberOfSigmas) {
    const drivers::WorldMesh room = testing::box_room();
    const RobotDescription robot;
    drivers::SimulatedRobot sim(room, {2.0, 2.5, 0.0}, robot);
    NbvPlanner planner;
    MissionParams params;
    params.localizer.correction_sigmas = -1.0;
    try {
        Mission mission(sim.scanner(), sim.camera(), sim.base(), robot, planner, params);
        FAIL() << "a negative correction_sigmas was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("correction_sigmas"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace nbv
