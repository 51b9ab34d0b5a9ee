// The ScanMap on simulated images: registration against the model, loop closing by SLERP and by
// the pose graph on the same loop, and the model following pose changes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/registration/map_loop_closing.hpp"
#include "nbv/engine/registration/scan_map.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

double rotation_deg(const Eigen::Isometry3d& T) {
    return rad_to_deg(Eigen::AngleAxisd(T.linear()).angle());
}

struct Ring {
    std::vector<SurfelCloud> clouds;
    std::vector<Eigen::Isometry3d> odometry, truth;
};

// Six images at one place in room B, 60 deg apart, turned by a base with three times the
// default drift (a FastRoomScan ring).
const Ring& ring() {
    static const Ring r = [] {
        Ring ring;
        const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
        const RobotDescription robot;
        drivers::SimulationConfig config;
        config.seed = 77;
        config.base.turn_noise = 0.03;
        drivers::SimulatedRobot sim(world, {9.0, 4.0, 0.2}, robot, config);
        for (int k = 0; k < 6; ++k) {
            if (k > 0 && !sim.base().rotate(deg_to_rad(60)).completed) throw std::runtime_error("blocked");
            const ProcessedScan scan =
                process_depth_image(sim.scanner().acquire().image, sim.camera().capture(), robot);
            ring.clouds.push_back(surfels_from_mesh(scan.mesh));
            ring.odometry.push_back(sim.base().odometry().to_isometry() * robot.T_robot_scanner);
            ring.truth.push_back(sim.true_pose().to_isometry() * robot.T_robot_scanner);
        }
        return ring;
    }();
    return r;
}

ScanMap map_of_ring(const ScanMapParams& params) {
    const Ring& r = ring();
    ScanMap map(params);
    for (int k = 0; k < 6; ++k) {
        const Eigen::Isometry3d guess =
            k == 0 ? r.odometry[0]
                   : map.scan(k - 1).T_map_scan * r.odometry[k - 1].inverse() * r.odometry[k];
        map.add_scan("ring" + std::to_string(k), r.clouds[k], guess);
    }
    return map;
}

// Worst error of the poses relative to the first image, against the truth.
std::pair<double, double> worst_error(const std::vector<Eigen::Isometry3d>& poses) {
    const Ring& r = ring();
    double t = 0, rot = 0;
    for (std::size_t k = 1; k < poses.size(); ++k) {
        const Eigen::Isometry3d e = (r.truth[0].inverse() * r.truth[k]).inverse() *
                                    (poses[0].inverse() * poses[k]);
        t = std::max(t, e.translation().norm()), rot = std::max(rot, rotation_deg(e));
    }
    return {t, rot};
}

TEST(ScanMap, ImagesRegisterAgainstTheOverlappingModel) {
    const ScanMap map = map_of_ring({});
    for (int k = 1; k < 6; ++k) {
        ASSERT_TRUE(map.scan(k).registered) << map.scan(k).failure;
        EXPECT_EQ(map.scan(k).model_images.size(), static_cast<std::size_t>(k));  // all before it
    }
    EXPECT_EQ(map.constraints().size(), 5u);
    const auto [t, r] = worst_error(map.poses());
    const auto [t_odo, r_odo] = worst_error(ring().odometry);
    std::printf("ring against the model: worst error %.4f m %.3f deg (odometry %.4f m %.3f deg)\n",
                t, r, t_odo, r_odo);
    EXPECT_LT(t, 0.01);
    EXPECT_LT(r, 0.2);
    EXPECT_GT(r_odo, 1.0);  // there was drift to correct
}

// A base on a flat floor knows its roll and pitch: a registration that tilts the image further
// from its guess than the limit allows is not believed, whatever it finds.
TEST(ScanMap, ARegistrationThatTiltsTheImageBeyondTheLimitFails) {
    const Ring& r = ring();
    // The second image's guess tilted by 2 deg about the scanner: registration levels it again.
    Eigen::Isometry3d tilted = r.truth[1];
    tilted.linear() = Eigen::AngleAxisd(deg_to_rad(2.0), Eigen::Vector3d::UnitX()).toRotationMatrix() * tilted.linear();
    const CorrectionLimit generous{0.3, deg_to_rad(5.0)};
    CorrectionLimit level = generous;
    level.tilt_rad = deg_to_rad(0.5);
    ScanMap map;
    map.add_scan("first", r.clouds[0], r.truth[0]);
    const int free_tilt = map.add_scan("free", r.clouds[1], tilted, generous);
    ASSERT_TRUE(map.scan(free_tilt).registered) << map.scan(free_tilt).failure;
    EXPECT_LT(rotation_deg(r.truth[1].inverse() * map.scan(free_tilt).T_map_scan), 0.2);
    const int bounded = map.add_scan("bounded", r.clouds[1], tilted, level);
    EXPECT_FALSE(map.scan(bounded).registered);
    EXPECT_EQ(map.scan(bounded).registration.rejection, Rejection::Tilted);
    EXPECT_NE(map.scan(bounded).failure.find("tilted the image 2"), std::string::npos) << map.scan(bounded).failure;
}

// The planar covariance knows directions: a correction of 10 cm along X is 0.7 sigma where the
// guess is uncertain by 15 cm along X, and 5 sigma where it is uncertain by 2 cm along X (and
// 15 cm along Y): refused there, as an image sliding along a corridor the odometry drove.
TEST(ScanMap, ACorrectionTheOdometryKnowsToBeTooLargeInItsDirectionIsRefused) {
    const Ring& r = ring();
    Eigen::Isometry3d off = r.truth[1];
    off.translation().x() += 0.10;
    const auto covariance = [](double sx, double sy) {
        return Eigen::Vector3d(sx * sx, sy * sy, std::pow(deg_to_rad(2.0), 2)).asDiagonal().toDenseMatrix();
    };
    EXPECT_NEAR(planar_correction_sigmas(r.truth[1], off, covariance(0.02, 0.15)), 5.0, 1e-9);
    EXPECT_THROW(planar_correction_sigmas(r.truth[1], off, Eigen::Matrix3d::Zero()), std::invalid_argument);
    CorrectionLimit along_x{0.3, deg_to_rad(5.0)};
    along_x.planar_covariance = covariance(0.15, 0.02);
    along_x.max_planar_sigmas = 4.0;
    CorrectionLimit across_x = along_x;
    across_x.planar_covariance = covariance(0.02, 0.15);
    ScanMap map;
    map.add_scan("first", r.clouds[0], r.truth[0]);
    const int believed = map.add_scan("uncertain along x", r.clouds[1], off, along_x);
    ASSERT_TRUE(map.scan(believed).registered) << map.scan(believed).failure;
    EXPECT_LT((map.scan(believed).T_map_scan.translation() - r.truth[1].translation()).norm(), 0.01);
    const int refused = map.add_scan("certain along x", r.clouds[1], off, across_x);
    EXPECT_FALSE(map.scan(refused).registered);
    EXPECT_EQ(map.scan(refused).registration.rejection, Rejection::CorrectionImprobable);
    EXPECT_NE(map.scan(refused).failure.find("sigma of the odometry's uncertainty"), std::string::npos)
        << map.scan(refused).failure;
    EXPECT_TRUE(map.scan(refused).T_map_scan.isApprox(off)) << "the guess is kept";
    // ... out of the model, which holds the registered images only.
    EXPECT_EQ(map.model().size(), map.merged({0, believed}).size());
    // Where it converged is kept as a hypothesis; registered again from there it is the image
    // as it would be, and nothing changes until it is taken.
    ASSERT_TRUE(map.scan(refused).refused_by_limit.has_value());
    EXPECT_LT((map.scan(refused).refused_by_limit->translation() - r.truth[1].translation()).norm(), 0.01);
    EXPECT_FALSE(map.scan(believed).refused_by_limit.has_value());
    const MappedScan again =
        map.registered_from(refused, *map.scan(refused).refused_by_limit, CorrectionLimit{0.15, deg_to_rad(3.0)});
    ASSERT_TRUE(again.registered) << again.failure;
    EXPECT_FALSE(map.scan(refused).registered);
    const std::size_t constraints = map.constraints().size();
    EXPECT_THROW(map.accept_registration(refused, MappedScan{}), std::invalid_argument);
    map.accept_registration(refused, again);
    EXPECT_TRUE(map.scan(refused).registered);
    EXPECT_LT((map.scan(refused).T_map_scan.translation() - r.truth[1].translation()).norm(), 0.01);
    EXPECT_EQ(map.constraints().size(), constraints + 1);
    EXPECT_EQ(map.model().size(), map.merged({0, believed, refused}).size());
    // From the guess, within the tight bound, it fails again, and says why: nothing to take.
    const MappedScan from_guess = map.registered_from(refused, off, across_x);
    EXPECT_FALSE(from_guess.registered);
    EXPECT_EQ(from_guess.registration.rejection, Rejection::CorrectionImprobable);
}

TEST(ScanMap, SlerpAndPoseGraphCloseTheSameLoop) {
    // Each image registered against the one before only, so that the ring leaves a loop error.
    ScanMapParams chain;
    chain.max_model_images = 1;
    const ScanMap chained = map_of_ring(chain);
    const auto [t0, r0] = worst_error(chained.poses());
    for (const auto method : {LoopClosingMethod::Slerp, LoopClosingMethod::PoseGraph}) {
        ScanMap map = chained;
        const std::uint64_t revision = map.revision();
        const LoopClosure loop = close_loop(map, 0, 5, method);
        ASSERT_TRUE(loop.closed) << loop.failure;
        EXPECT_GT(map.revision(), revision);
        const auto [t, r] = worst_error(map.poses());
        std::printf("%s: loop error %.4f m %.3f deg -> %.5f m %.4f deg; worst pose error %.4f m "
                    "%.3f deg (chained %.4f m %.3f deg)\n",
                    method == LoopClosingMethod::Slerp ? "slerp" : "pose graph",
                    loop.error_before.translation().norm(), rotation_deg(loop.error_before),
                    loop.error_after.translation().norm(), rotation_deg(loop.error_after), t, r,
                    t0, r0);
        EXPECT_LT(loop.error_after.translation().norm(), 0.01);
        EXPECT_LT(rotation_deg(loop.error_after), 0.2);
        EXPECT_LT(t, 0.01);
        EXPECT_LT(r, 0.2);
        EXPECT_TRUE(map.scan(0).T_map_scan.isApprox(chained.scan(0).T_map_scan, 1e-9));
    }
}

TEST(ScanMap, TheModelFollowsPoseChanges) {
    ScanMap map = map_of_ring({});
    const SurfelCloud before = map.model();
    EXPECT_GT(before.size(), 1000u);
    std::vector<Eigen::Isometry3d> poses = map.poses();
    Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
    shift.translation() = Eigen::Vector3d(1.0, -2.0, 0.0);
    for (auto& T : poses) T = shift * T;
    const std::uint64_t revision = map.revision();
    map.set_poses(poses);
    EXPECT_EQ(map.revision(), revision + 1);
    const SurfelCloud& after = map.model();
    // The same surfels moved (a few may fall into other voxels by rounding at cell borders).
    EXPECT_NEAR(static_cast<double>(after.size()), static_cast<double>(before.size()), 1e-3 * before.size());
    const auto weighted_mean = [](const SurfelCloud& c) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        double w = 0;
        for (std::size_t i = 0; i < c.size(); ++i) sum += c.points[i].cast<double>() * c.weight[i], w += c.weight[i];
        return std::pair<Eigen::Vector3d, double>(sum / w, w);
    };
    const auto [mean_before, w_before] = weighted_mean(before);
    const auto [mean_after, w_after] = weighted_mean(after);
    EXPECT_NEAR(w_after, w_before, 1e-6 * w_before);
    EXPECT_TRUE((mean_after - mean_before).isApprox(shift.translation(), 1e-4));
    EXPECT_THROW(map.set_poses({}), std::invalid_argument);
}

}  // namespace
}  // namespace nbv

namespace nbv {
namespace {

// A view mostly into what the model has not seen fails; once a later image between it and the
// model registers, it tries again from its guess moved by its share of the error found there.
TEST(ScanMap, AFlaggedImageRegistersOnASecondTryOnceTheNextOneDid) {
    const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
    // The paper's 0.8 m platform, whose images these poses were chosen on (with the default
    // robot's the next image does not converge either: issue 23's registration).
    const RobotDescription robot = testing::rosete_robot();
    const auto image = [&](const Pose2& pose, std::uint64_t seed) {
        drivers::SimulationConfig config;
        config.seed = seed;
        drivers::SimulatedRobot sim(world, pose, robot, config);
        return surfels_from_mesh(process_depth_image(sim.scanner().acquire().image, sim.camera().capture(), robot).mesh);
    };
    const auto at = [&](const Pose2& pose) { return pose.to_isometry() * robot.T_robot_scanner; };
    // A ring in room A (at the truth); 5 m along the corridor looking east (through the door
    // room A saw little of it); in the corridor at the door looking north-east, into room A and
    // along the corridor.
    const Pose2 far{4.8, 1.0, 0.0}, door{2.95, 1.0, M_PI / 4};
    // Both guesses off by the same drift: 12 cm and 2 deg.
    Eigen::Isometry3d drift = Eigen::Isometry3d::Identity();
    drift.linear() = Eigen::AngleAxisd(deg_to_rad(2.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    drift.translation() = Eigen::Vector3d(0.1, -0.07, 0.0);
    const CorrectionLimit limit{0.3, deg_to_rad(5.0)};
    ScanMapParams params;  // as a mission's: planar, the guess kept along a corridor's axis
    params.icp.planar = true;
    params.icp.keep_guess_in_degenerate_directions = true;
    params.check_free_space = true;
    ScanMap map(params);
    for (int k = 0; k < 3; ++k) {
        const Pose2 room{4.6, 4.0, deg_to_rad(-130.0 + 120.0 * k)};
        map.add_scan("room" + std::to_string(k), image(room, 31 + k), at(room));
    }
    const int skipped = map.add_scan("far", image(far, 34), drift * at(far), limit);
    ASSERT_FALSE(map.scan(skipped).registered) << "the far view should fail first";
    std::printf("far view, first try: %s\n", map.scan(skipped).failure.c_str());
    const int next = map.add_scan("door", image(door, 35), drift * at(door), limit);
    ASSERT_TRUE(map.scan(next).registered) << map.scan(next).failure;
    EXPECT_TRUE(map.retry_skipped(0, [](int) { return 1.0; }).empty());
    const std::vector<ScanMap::SecondTry> tries = map.retry_skipped(next, [](int) { return 1.0; });
    ASSERT_EQ(tries.size(), 1u);
    EXPECT_EQ(tries[0].index, skipped);
    ASSERT_TRUE(tries[0].registered) << map.scan(skipped).failure;
    EXPECT_TRUE(map.scan(skipped).registered);
    const Eigen::Isometry3d error = at(far).inverse() * map.scan(skipped).T_map_scan;
    EXPECT_LT(error.translation().norm(), 0.02);
    EXPECT_LT(rotation_deg(error), 0.3);
    EXPECT_TRUE(map.retry_skipped(next, [](int) { return 1.0; }).empty()) << "nothing left to try";
}

TEST(ScanMap, BadParametersAndConstraintsAreRefused) {
    ScanMapParams bad;
    bad.overlap_distance_m = 0;
    EXPECT_THROW(ScanMap{bad}, std::invalid_argument);
    bad = {};
    bad.max_model_images = 0;
    EXPECT_THROW(ScanMap{bad}, std::invalid_argument);
    bad = {};
    bad.overlap_tie = -0.1;
    try {
        ScanMap{bad};
        ADD_FAILURE() << "a negative overlap_tie was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("overlap_tie"), std::string::npos) << e.what();
    }
    ScanMap map;
    map.add_scan("only", SurfelCloud{}, Eigen::Isometry3d::Identity());
    EXPECT_THROW(map.add_constraint(PoseConstraint{0, 1}), std::invalid_argument);
    EXPECT_THROW(map.add_constraint(PoseConstraint{0, 0}), std::invalid_argument);

    // The graph's parameters, and an odometry measurement from an image the map does not hold:
    // refused before the image is added.
    bad = {};
    bad.graph.enabled = true;
    bad.graph.registration_sigma_m = 0;
    EXPECT_THROW(ScanMap{bad}, std::invalid_argument);
    ScanMapParams with_graph;
    with_graph.graph.enabled = true;
    ScanMap graph_map(with_graph);
    graph_map.add_scan("first", SurfelCloud{}, Eigen::Isometry3d::Identity());
    OdometryMeasurement from_nowhere;
    from_nowhere.from = 3;
    try {
        graph_map.add_scan("second", SurfelCloud{}, Eigen::Isometry3d::Identity(), std::nullopt, from_nowhere);
        ADD_FAILURE() << "an odometry measurement from image 3 of 1 was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("odometry"), std::string::npos) << e.what();
    }
    EXPECT_EQ(graph_map.size(), 1u);
}

}  // namespace
}  // namespace nbv
