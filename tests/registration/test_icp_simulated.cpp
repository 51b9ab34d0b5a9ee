// ICP on simulated depth images of the built-in building, against the simulator's truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "nbv/engine/math/random.hpp"
#include "nbv/engine/registration/icp.hpp"
#include "nbv/engine/registration/loop_closing.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

struct Scan {
    SurfelCloud surfels;
    Eigen::Isometry3d T_world_scanner;
};

class IcpSimulated : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        world_ = new drivers::WorldMesh(drivers::load_world(testing::builtin_world()));
    }
    static void TearDownTestSuite() { delete world_; }

    // Images of the paper's 0.8 m platform: the figures these tests hold were measured on them
    // (with the default 0.55 m robot's images one of the 100 large errors slides 1.0 m, and the
    // weighting's rotation gain over six room pairs is 8%, not 10%: issue 23's registration).
    static Scan scan_at(const Pose2& pose, std::uint64_t seed) {
        const RobotDescription robot = testing::rosete_robot();
        drivers::SimulationConfig config;
        config.seed = seed;
        drivers::SimulatedRobot sim(*world_, pose, robot, config);
        const ProcessedScan scan =
            process_depth_image(sim.scanner().acquire().image, sim.camera().capture(), robot);
        return {surfels_from_mesh(scan.mesh), pose.to_isometry() * robot.T_robot_scanner};
    }
    static drivers::WorldMesh* world_;
};
drivers::WorldMesh* IcpSimulated::world_ = nullptr;

double rotation_deg(const Eigen::Isometry3d& T) {
    return rad_to_deg(Eigen::AngleAxisd(T.linear()).angle());
}

// A random rigid error: translation up to max_m in a random direction, rotation up to max_rad
// about a random axis.
Eigen::Isometry3d random_error(Rng& rng, double max_m, double max_rad) {
    Eigen::Vector3d dir(rng.normal(), rng.normal(), rng.normal());
    Eigen::Vector3d axis(rng.normal(), rng.normal(), rng.normal());
    Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
    E.translation() = dir.normalized() * rng.uniform(0.0, max_m);
    E.linear() = Eigen::AngleAxisd(rng.uniform(0.0, max_rad), axis.normalized()).toRotationMatrix();
    return E;
}

TEST_F(IcpSimulated, RecoversTheTruePoseFromLargeInitialErrors) {
    // Pairs of images in the rooms and the corridor, the second 0.2-0.4 m and 20-40 deg from the
    // first (as between the images of a FastRoomScan ring or successive views).
    const std::vector<Pose2> places = {{2.0, 3.3, 0.5}, {4.0, 5.5, -2.5}, {8.0, 4.0, 0.3},
                                       {10.5, 5.5, 2.6}, {6.0, -2.0, -0.4}, {8.5, -3.0, 2.0},
                                       {3.0, 1.0, 0.1}, {11.0, 1.0, 3.0}, {1.5, 5.5, -1.0},
                                       {5.0, -3.5, 1.2}};
    Rng rng(2024);
    int good = 0, accepted = 0, total = 0;
    double worst_t = 0, worst_r = 0;
    for (std::size_t k = 0; k < places.size(); ++k) {
        const Pose2 a = places[k];
        const Scan target = scan_at(a, 10 + k);
        const RegistrationTarget prepared = prepare_target(target.surfels);
        for (int trial = 0, draws = 0; trial < 10 && draws < 50; ++draws) {
            const double yaw = (rng.uniform() < 0.5 ? -1 : 1) * deg_to_rad(rng.uniform(20, 40));
            const double step = rng.uniform(0.2, 0.4), heading = rng.uniform(-3.14, 3.14);
            const Pose2 b{a.x_m + step * std::cos(heading), a.y_m + step * std::sin(heading),
                          a.yaw_rad + yaw};
            Scan source;
            try {
                source = scan_at(b, 1000 + 50 * k + draws);
            } catch (const std::invalid_argument&) {
                continue;  // that place is in the furniture: draw another
            }
            ++trial;
            const Eigen::Isometry3d truth = target.T_world_scanner.inverse() * source.T_world_scanner;
            const Eigen::Isometry3d guess = random_error(rng, 0.5, deg_to_rad(15)) * truth;
            const IcpResult r =
                register_icp(prepared, prepare_source(source.surfels), guess, IcpParams{});
            const Eigen::Isometry3d error = truth.inverse() * r.T_target_source;
            const double t_err = error.translation().norm(), r_err = rotation_deg(error);
            ++total;
            accepted += r.accepted();
            if (t_err < 0.02 && r_err < 0.5) {
                ++good;
                worst_t = std::max(worst_t, t_err), worst_r = std::max(worst_r, r_err);
            } else {
                std::printf("miss at place %zu trial %d: %.3f m %.2f deg (%s)\n", k, trial, t_err,
                            r_err, r.failure.c_str());
            }
            // A result that is accepted is right.
            if (r.accepted()) {
                EXPECT_TRUE(t_err < 0.05 && r_err < 1.0) << t_err << " m " << r_err;
            }
        }
    }
    std::printf("%d of %d within 2 cm and 0.5 deg (worst of those %.4f m, %.3f deg), %d accepted\n",
                good, total, worst_t, worst_r, accepted);
    ASSERT_EQ(total, 100);
    EXPECT_GE(good, 0.95 * total);
}

TEST_F(IcpSimulated, FastRoomScanRingClosesWithOdometryDrift) {
    // Six images at one place in room B, 60 deg apart, turned by the drifting base; each is
    // registered against the one before, the last also against the first, then the loop error
    // is spread over the ring.
    const RobotDescription robot;
    drivers::SimulationConfig config;
    config.seed = 77;
    config.base.turn_noise = 0.03;  // three times the default drift, so there is a loop to close
    drivers::SimulatedRobot sim(*world_, {9.0, 4.0, 0.2}, robot, config);
    std::vector<SurfelCloud> clouds;
    std::vector<Eigen::Isometry3d> odometry, truth;
    for (int k = 0; k < 6; ++k) {
        if (k > 0) {
            ASSERT_TRUE(sim.base().rotate(deg_to_rad(60)).completed);
        }
        const ProcessedScan scan =
            process_depth_image(sim.scanner().acquire().image, sim.camera().capture(), robot);
        clouds.push_back(surfels_from_mesh(scan.mesh));
        odometry.push_back(sim.base().odometry().to_isometry() * robot.T_robot_scanner);
        truth.push_back(sim.true_pose().to_isometry() * robot.T_robot_scanner);
    }
    std::vector<Eigen::Isometry3d> chained = {odometry.front()};
    for (int k = 1; k < 6; ++k) {
        const Eigen::Isometry3d guess = odometry[k - 1].inverse() * odometry[k];
        const IcpResult r = register_icp(clouds[k - 1], clouds[k], guess);
        ASSERT_TRUE(r.accepted()) << "image " << k << ": " << r.failure;
        chained.push_back(chained.back() * r.T_target_source);
    }
    const IcpResult closing =
        register_icp(clouds.front(), clouds.back(), chained.front().inverse() * chained.back());
    ASSERT_TRUE(closing.accepted()) << closing.failure;
    const Eigen::Isometry3d before = loop_error(chained, closing.T_target_source);
    const auto closed = distribute_loop_error(chained, closing.T_target_source);
    const Eigen::Isometry3d after = loop_error(closed, closing.T_target_source);
    EXPECT_LT(after.translation().norm(), 1e-6);
    double worst_t = 0, worst_r = 0;
    for (int k = 1; k < 6; ++k) {
        const Eigen::Isometry3d error = (truth[0].inverse() * truth[k]).inverse() *
                                        (closed[0].inverse() * closed[k]);
        worst_t = std::max(worst_t, error.translation().norm());
        worst_r = std::max(worst_r, rotation_deg(error));
    }
    std::printf("ring: loop error before closing %.4f m %.3f deg; after, worst pose error "
                "against the truth %.4f m %.3f deg\n",
                before.translation().norm(), rotation_deg(before), worst_t, worst_r);
    EXPECT_LT(worst_t, 0.01);
    EXPECT_LT(worst_r, 0.2);
}

TEST_F(IcpSimulated, AGuessCloserThanTheCoarsestVoxelMayStartOneLevelFiner) {
    // Room B, two places 0.3 m apart; the guess 6 cm and 1.5 deg off. Started at the 0.2 m level
    // (first_level 1) the pair registers as well as through the whole pyramid.
    const Scan target = scan_at({9.0, 4.0, 0.2}, 501), source = scan_at({8.75, 3.85, 0.35}, 502);
    const Eigen::Isometry3d truth = target.T_world_scanner.inverse() * source.T_world_scanner;
    Eigen::Isometry3d guess = truth;
    guess.translation() += Eigen::Vector3d(0.05, -0.03, 0.0);
    guess.linear() = Eigen::AngleAxisd(deg_to_rad(1.5), Eigen::Vector3d::UnitZ()).toRotationMatrix() * guess.linear();
    IcpParams finer;
    finer.first_level = 1;
    for (const IcpParams& params : {IcpParams{}, finer}) {
        const IcpResult r = register_icp(target.surfels, source.surfels, guess, params);
        ASSERT_TRUE(r.accepted()) << r.failure;
        const Eigen::Isometry3d error = truth.inverse() * r.T_target_source;
        EXPECT_LT(error.translation().norm(), 0.01);
        EXPECT_LT(rotation_deg(error), 0.2);
    }
    IcpParams none;
    none.first_level = static_cast<int>(none.voxel_sizes_m.size());
    EXPECT_THROW(register_icp(target.surfels, source.surfels, guess, none), std::invalid_argument);
}

TEST_F(IcpSimulated, APlanarRegistrationSolvesYawAndFloorTranslationOnly) {
    // Room B, the target in the world frame (Z up, as a mission's map); the source's guess 0.25 m
    // and 6 deg off on the floor, and also 1.5 cm too high and tilted 0.2 deg. Planar, the result
    // keeps the guess's height and vertical exactly and finds the floor pose within what that
    // wrong height and tilt allow; all six free, the height goes back towards the truth.
    const Scan a = scan_at({9.0, 4.0, 0.2}, 511), b = scan_at({8.7, 3.8, 0.5}, 512);
    SurfelCloud target;
    target.append(a.surfels, a.T_world_scanner);
    const Eigen::Isometry3d truth = b.T_world_scanner;
    Eigen::Isometry3d floor_error = Eigen::Isometry3d::Identity();
    floor_error.linear() = Eigen::AngleAxisd(deg_to_rad(6.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    floor_error.translation() = Eigen::Vector3d(0.2, -0.15, 0.0);
    Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
    lift.linear() = Eigen::AngleAxisd(deg_to_rad(0.2), Eigen::Vector3d::UnitX()).toRotationMatrix();
    lift.translation() = Eigen::Vector3d(0.0, 0.0, 0.015);
    IcpParams planar;
    planar.planar = true;
    const auto vertical_deg = [](const Eigen::Isometry3d& x, const Eigen::Isometry3d& y) {
        return rad_to_deg(std::acos(std::clamp((x.linear() * y.linear().transpose())(2, 2), -1.0, 1.0)));
    };
    const RegistrationTarget prepared = prepare_target(target);
    const std::vector<SurfelCloud> source = prepare_source(b.surfels);
    {
        const Eigen::Isometry3d guess = floor_error * truth;  // the true height and vertical
        const IcpResult r = register_icp(prepared, source, guess, planar);
        ASSERT_TRUE(r.accepted()) << r.failure;
        const Eigen::Isometry3d error = truth.inverse() * r.T_target_source;
        EXPECT_LT(error.translation().norm(), 0.01);
        EXPECT_LT(rotation_deg(error), 0.2);
        EXPECT_NEAR(r.T_target_source.translation().z(), truth.translation().z(), 1e-9);
        EXPECT_LT(vertical_deg(r.T_target_source, truth), 1e-6);
    }
    const Eigen::Isometry3d guess = lift * floor_error * truth;
    const IcpResult r = register_icp(prepared, source, guess, planar);
    ASSERT_TRUE(r.accepted()) << r.failure;
    EXPECT_NEAR(r.T_target_source.translation().z(), guess.translation().z(), 1e-9);
    EXPECT_LT(vertical_deg(r.T_target_source, guess), 1e-6);
    const Eigen::Vector2d floor_miss = (r.T_target_source.translation() - truth.translation()).head<2>();
    EXPECT_LT(floor_miss.norm(), 0.03);
    const IcpResult free = register_icp(prepared, source, guess, IcpParams{});
    ASSERT_TRUE(free.accepted()) << free.failure;
    EXPECT_LT(std::abs(free.T_target_source.translation().z() - truth.translation().z()), 0.01);
    EXPECT_LT(vertical_deg(free.T_target_source, truth), 0.1);
}

TEST_F(IcpSimulated, InverseVarianceWeightingLowersTheRotationErrorOfRoomPairs) {
    // Two images in room A 0.3 m and 10 deg apart, with the range noise of six seeds. With pure
    // range noise a far surfel of few points is as exact along its normal as the noise allows
    // and carries the rotation's lever arm; weighing pairs by point counts lets the dense near
    // field decide instead.
    const Pose2 a{2.0, 3.3, 0.5}, b{2.3, 3.3, 0.5 + deg_to_rad(10)};
    IcpParams by_variance;
    by_variance.finest_weighting = SurfelWeighting::InverseVariance;
    double count_deg = 0, variance_deg = 0, count_mm = 0, variance_mm = 0;
    const int seeds = 6;
    int smaller_rotation = 0;
    for (int k = 0; k < seeds; ++k) {
        const Scan target = scan_at(a, 201 + 2 * k), source = scan_at(b, 202 + 2 * k);
        const Eigen::Isometry3d truth = target.T_world_scanner.inverse() * source.T_world_scanner;
        // The weighting does not change what is prepared: both register the same pyramids.
        const RegistrationTarget prepared = prepare_target(target.surfels);
        const std::vector<SurfelCloud> pyramid = prepare_source(source.surfels);
        const IcpResult by_count = register_icp(prepared, pyramid, Eigen::Isometry3d::Identity());
        const IcpResult variance = register_icp(prepared, pyramid, Eigen::Isometry3d::Identity(), by_variance);
        ASSERT_TRUE(by_count.accepted()) << by_count.failure;
        ASSERT_TRUE(variance.accepted()) << variance.failure;
        const Eigen::Isometry3d e_count = truth.inverse() * by_count.T_target_source;
        const Eigen::Isometry3d e_variance = truth.inverse() * variance.T_target_source;
        std::printf("seed %d: point count %.3f mm %.4f deg, inverse variance %.3f mm %.4f deg\n", k,
                    1000 * e_count.translation().norm(), rotation_deg(e_count),
                    1000 * e_variance.translation().norm(), rotation_deg(e_variance));
        smaller_rotation += rotation_deg(e_variance) < rotation_deg(e_count);
        count_deg += rotation_deg(e_count) / seeds, variance_deg += rotation_deg(e_variance) / seeds;
        count_mm += 1000 * e_count.translation().norm() / seeds;
        variance_mm += 1000 * e_variance.translation().norm() / seeds;
    }
    std::printf("mean: point count %.3f mm %.4f deg, inverse variance %.3f mm %.4f deg\n", count_mm,
                count_deg, variance_mm, variance_deg);
    // Measured: smaller on all six seeds, 0.0059 against 0.0075 deg; translation about equal.
    EXPECT_GE(smaller_rotation, 5);
    EXPECT_LT(variance_deg, 0.9 * count_deg);
    EXPECT_LT(variance_mm, 1.0);  // both far below the 1 cm range noise
    EXPECT_LT(count_mm, 1.0);
}

}  // namespace
}  // namespace nbv
