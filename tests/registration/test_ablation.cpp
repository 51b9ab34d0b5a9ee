// Ablation of the pairing distance and error terms on simulated corridors: geometry only, with
// remission (the laser's own texture), and with the camera's color in the pairing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/math/random.hpp"
#include "nbv/engine/registration/icp.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

struct Outcome {
    const char* name;
    IcpParams params;
    int good = 0;            ///< within 2 cm and 0.5 deg of the truth
    int accepted_wrong = 0;  ///< accepted although off
    std::vector<double> errors_m;
    double median_m() {
        std::sort(errors_m.begin(), errors_m.end());
        return errors_m.empty() ? 0.0 : errors_m[errors_m.size() / 2];
    }
};

std::vector<Outcome> modes() {
    IcpParams geometry;
    geometry.lambda_remission_m2 = 0, geometry.remission_residual_weight = 0;
    IcpParams color;
    color.lambda_color_m2 = 0.01;  // a color difference of 0.1 counts like 1 cm
    IcpParams significant;  // remission gradients the neighbours do not support shrunk away
    significant.remission_gradient_min_f = 4.0;
    return {{"geometry only", geometry, 0, 0, {}}, {"geometry + remission", IcpParams{}, 0, 0, {}},
            {"geometry + remission + color", color, 0, 0, {}},
            {"geometry + significant remission", significant, 0, 0, {}}};
}

SurfelCloud scan_at(const drivers::WorldMesh& world, const Pose2& pose, std::uint64_t seed) {
    const RobotDescription robot;
    drivers::SimulationConfig config;
    config.seed = seed;
    drivers::SimulatedRobot sim(world, pose, robot, config);
    return surfels_from_mesh(process_depth_image(sim.scanner().acquire().image, sim.camera().capture(), robot).mesh);
}

// Pairs 0.3 m / 10 deg apart along a corridor in `world`, the guess off along the corridor
// (world x) by min_m..max_m in either direction and up to 3 deg in yaw.
std::vector<Outcome> run_ablation(const drivers::WorldMesh& world, double min_m, double max_m,
                                  const char* scene) {
    const RobotDescription robot;
    const auto scan = [&](const Pose2& pose, std::uint64_t seed) { return scan_at(world, pose, seed); };
    std::vector<Outcome> outcomes = modes();
    Rng rng(11);
    const int trials = 12;
    for (int t = 0; t < trials; ++t) {
        const Pose2 a{8.0 + t, 1.1, rng.uniform(-0.2, 0.2)};
        const Pose2 b{a.x_m + 0.3, 1.1, a.yaw_rad + deg_to_rad(10)};
        const SurfelCloud target = scan(a, 100 + t), source = scan(b, 200 + t);
        const Eigen::Isometry3d T_world_a = a.to_isometry() * robot.T_robot_scanner;
        const Eigen::Isometry3d truth = T_world_a.inverse() * (b.to_isometry() * robot.T_robot_scanner);
        Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
        error.translation().x() = (rng.uniform() < 0.5 ? -1 : 1) * rng.uniform(min_m, max_m);
        error.linear() = Eigen::AngleAxisd(deg_to_rad(rng.uniform(-3, 3)), Eigen::Vector3d::UnitZ())
                             .toRotationMatrix();
        const Eigen::Isometry3d guess = T_world_a.inverse() * error * T_world_a * truth;
        for (Outcome& o : outcomes) {
            const IcpResult r = register_icp(target, source, guess, o.params);
            const Eigen::Isometry3d e = truth.inverse() * r.T_target_source;
            const double t_err = e.translation().norm();
            const double r_err = rad_to_deg(Eigen::AngleAxisd(e.linear()).angle());
            const bool good = t_err < 0.02 && r_err < 0.5;
            o.good += good;
            o.accepted_wrong += r.accepted() && !good;
            o.errors_m.push_back(t_err);
        }
    }
    for (Outcome& o : outcomes) {
        std::printf("%s, %-28s %2d of %d within 2 cm / 0.5 deg, median error %.3f m, %d accepted "
                    "while wrong\n", scene, o.name, o.good, trials, o.median_m(), o.accepted_wrong);
    }
    return outcomes;
}

TEST(Ablation, RemissionHoldsThePoseWhereTheCorridorsGeometrySlides) {
    // Plain walls, floor and ceiling: nothing but the stripes fixes the pose along the corridor.
    auto o = run_ablation(testing::repeated_corridor(30.0f, 100.0f), 0.2, 0.5, "plain corridor");
    EXPECT_LE(o[0].good, 2);
    EXPECT_EQ(o[0].accepted_wrong, 0);  // and geometry alone knows it is degenerate
    EXPECT_GE(o[1].good, 11);
    EXPECT_EQ(o[1].accepted_wrong, 0);
    EXPECT_GE(o[2].good, 11);
    // The stripes' gradients are significant: shrinking the unsupported ones keeps them.
    EXPECT_GE(o[3].good, 11);
    EXPECT_EQ(o[3].accepted_wrong, 0);
}

TEST(Ablation, PillarsEveryMetreDefeatAllThreeFromHalfAPeriod) {
    // Geometry that repeats every metre pulls toward the nearest pillar from 0.4-0.6 m off; the
    // stripes do not outweigh it (see docs/REGISTRATION.md). Recorded so that a change shows.
    auto o = run_ablation(testing::repeated_corridor(30.0f, 1.0f), 0.4, 0.6, "pillared corridor");
    EXPECT_GE(o[1].good, o[0].good);
    EXPECT_GE(o[0].good, 6);
}

// Exploration's mode: where the pairs leave the corridor's axis unconstrained (geometry only, plain
// walls), the guess is kept along it and the rest is solved and accepted.
TEST(Ablation, KeepingTheGuessAlongAnUnconstrainedAxisSolvesTheRest) {
    const drivers::WorldMesh world = testing::repeated_corridor(30.0f, 100.0f);
    const RobotDescription robot;
    IcpParams params;
    params.lambda_remission_m2 = 0, params.remission_residual_weight = 0, params.finest_remission_residual_weight = 0;
    params.keep_guess_in_degenerate_directions = true;
    for (int t = 0; t < 4; ++t) {
        const Pose2 a{10.0 + 2 * t, 1.1, 0.1}, b{10.3 + 2 * t, 1.1, 0.25};
        const Eigen::Isometry3d T_world_a = a.to_isometry() * robot.T_robot_scanner;
        const Eigen::Isometry3d truth = T_world_a.inverse() * (b.to_isometry() * robot.T_robot_scanner);
        // The guess: off along the corridor and, by 3 deg of yaw about the world's origin, across it.
        Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
        error.translation() = Eigen::Vector3d(t % 2 ? 0.15 : -0.15, 0.08, 0.0);
        error.linear() = Eigen::AngleAxisd(deg_to_rad(3.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const Eigen::Isometry3d guess = T_world_a.inverse() * error * T_world_a * truth;
        const IcpResult r = register_icp(scan_at(world, a, 300 + t), scan_at(world, b, 400 + t), guess, params);
        ASSERT_TRUE(r.accepted()) << r.failure;
        EXPECT_GE(r.degenerate_directions, 1);
        // In the world frame: across the corridor and in yaw as the truth, along it as the guess.
        const Eigen::Isometry3d world_result = T_world_a * r.T_target_source;
        const Eigen::Isometry3d world_truth = T_world_a * truth;
        const Eigen::Vector3d d = world_result.translation() - world_truth.translation();
        const Eigen::Vector3d off = (T_world_a * guess).translation() - world_truth.translation();
        ASSERT_GT(std::abs(off.x()), 0.05);
        EXPECT_NEAR(d.y(), 0.0, 0.02);
        // (Kept about the source's centroid, several metres ahead; undoing the 3 deg there moves
        // the scanner's own position along the axis by a few centimetres.)
        EXPECT_NEAR(d.x(), off.x(), 0.05);
        const double yaw_err = rad_to_deg(Eigen::AngleAxisd(world_truth.linear().transpose() * world_result.linear()).angle());
        EXPECT_LT(yaw_err, 0.5);
        // The default mode flags the same pair instead.
        IcpParams strict = params;
        strict.keep_guess_in_degenerate_directions = false;
        EXPECT_FALSE(register_icp(scan_at(world, a, 300 + t), scan_at(world, b, 400 + t), guess, strict).accepted());
    }
}

}  // namespace
}  // namespace nbv
