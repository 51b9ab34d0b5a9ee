// Camera calibration on simulated views of the built-in building: the simulator knows the true
// camera mount, the engine starts from a guess 3 cm and 2 deg off.
#include <gtest/gtest.h>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/acquisition/camera_calibration.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

std::vector<CalibrationView> calibration_views(const drivers::WorldMesh& world,
                                               const RobotDescription& robot) {
    // Views of textured corners of room A: the poster, the floor and the cabinet at several
    // depths, so that translation and rotation of the camera are told apart by parallax.
    const std::vector<Pose2> poses = {{1.6, 4.1, deg_to_rad(180)},
                                      {1.8, 3.0, deg_to_rad(150)},
                                      {1.6, 5.6, deg_to_rad(150)},
                                      {4.0, 5.0, deg_to_rad(-150)}};
    std::vector<CalibrationView> views;
    for (std::size_t k = 0; k < poses.size(); ++k) {
        drivers::SimulationConfig config;
        config.seed = 100 + k;
        drivers::SimulatedRobot sim(world, poses[k], robot, config);
        ProcessedScan scan = process_depth_image(sim.scanner().acquire().image, RgbImage{}, robot);
        views.push_back({std::move(scan.mesh), to_gray(sim.camera().capture())});
    }
    return views;
}

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return rad_to_deg(Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle());
}

TEST(CameraCalibration, RecoversTheMountFromAGuessOff3cmAnd2deg) {
    const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
    const RobotDescription robot;
    const std::vector<CalibrationView> views = calibration_views(world, robot);
    const Eigen::Isometry3d truth = robot.T_scanner_camera;
    const double ncc_truth = remission_intensity_ncc(views, robot.camera, truth);
    EXPECT_GT(ncc_truth, 0.6);

    const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> offsets = {
        {Eigen::Vector3d(1, 1, 1).normalized(), Eigen::Vector3d(1, -1, 0.5).normalized()},
        {Eigen::Vector3d(-1, 0.5, 0).normalized(), Eigen::Vector3d(0, 0.3, -1).normalized()},
    };
    for (const auto& [direction, axis] : offsets) {
        Eigen::Isometry3d guess = truth;
        guess.translation() += 0.03 * direction;
        guess.linear() = Eigen::AngleAxisd(deg_to_rad(2.0), axis) * truth.linear();
        const CameraCalibrationResult result = calibrate_camera(views, robot.camera, guess);
        const double t_error = (result.T_scanner_camera.translation() - truth.translation()).norm();
        const double r_error = rotation_error_deg(result.T_scanner_camera, truth);
        EXPECT_LT(t_error, 0.01) << "translation error " << t_error << " m";
        EXPECT_LT(r_error, 0.3) << "rotation error " << r_error << " deg";
        EXPECT_GT(result.ncc_final, result.ncc_initial);
        EXPECT_GT(result.points_used, 10000);
    }
}

}  // namespace
}  // namespace nbv
