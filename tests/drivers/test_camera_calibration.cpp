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
        // The peak constrains every direction; its sigmas are of the errors' size or smaller (a lower bound).
        EXPECT_TRUE(constrained(result)) << "weakest sigma " << result.weakest_sigma;
        std::printf("calibrated: error %.1f mm / %.3f deg; sigma x %.2f y %.2f z %.2f mm, rotation %.3f %.3f %.3f deg\n",
                    1000 * t_error, r_error, 1000 * result.sigma[0], 1000 * result.sigma[1], 1000 * result.sigma[2],
                    rad_to_deg(result.sigma[3]), rad_to_deg(result.sigma[4]), rad_to_deg(result.sigma[5]));
        EXPECT_LT(result.sigma.head<3>().maxCoeff(), 0.01);
        EXPECT_LT(rad_to_deg(result.sigma.tail<3>().maxCoeff()), 0.5);
    }
}

/// A flat wall 2 m ahead of the scanner painted with `paint(up_m, right_m)`, as a triangulated
/// scan and as the camera sees it through `mount`.
template <typename Paint>
CalibrationView painted_wall(const PinholeCamera& camera, const Eigen::Isometry3d& mount, Paint paint) {
    CalibrationView view;
    constexpr int rows = 120, cols = 160;  // 2.4 x 3.2 m at 2 cm
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const float up = -1.2f + 0.02f * r, right = -1.6f + 0.02f * c;
            view.mesh.vertices.emplace_back(up, right, 2.0f);
            view.mesh.normals.emplace_back(0.0f, 0.0f, -1.0f);
            view.mesh.remission.push_back(paint(up, right));
            if (r + 1 < rows && c + 1 < cols) {
                const auto i = static_cast<std::uint32_t>(r * cols + c);
                view.mesh.triangles.push_back({i, i + 1, i + cols});
                view.mesh.triangles.push_back({i + 1, i + cols + 1, i + cols});
            }
        }
    }
    view.image.width = camera.width_px, view.image.height = camera.height_px;
    view.image.value.assign(static_cast<std::size_t>(camera.width_px) * camera.height_px, 0.0f);
    for (int v = 0; v < camera.height_px; ++v) {
        for (int u = 0; u < camera.width_px; ++u) {
            const Eigen::Vector3d d = mount.linear() * Eigen::Vector3d((u - camera.cx_px) / camera.fx_px, (v - camera.cy_px) / camera.fy_px, 1.0);
            const Eigen::Vector3d p = mount.translation() + (2.0 - mount.translation().z()) / d.z() * d;
            view.image.value[static_cast<std::size_t>(v) * camera.width_px + u] = paint(static_cast<float>(p.x()), static_cast<float>(p.y()));
        }
    }
    return view;
}

TEST(CameraCalibration, AWallThatDoesNotConstrainTheMountIsSaidToNotConstrainIt) {
    const RobotDescription robot;
    const Eigen::Isometry3d truth = robot.T_scanner_camera;
    // Horizontal stripes only: nothing tells a sideways shift.
    const auto stripes = [](float up, float) { return 0.5f + 0.4f * std::sin(up * 12.0f); };
    const CameraCalibrationResult plain = calibrate_camera({painted_wall(robot.camera, truth, stripes)}, robot.camera, truth);
    EXPECT_FALSE(constrained(plain)) << "weakest sigma " << plain.weakest_sigma;
    std::printf("a striped wall: the weakest direction's sigma %.3g m (translation part %.2f %.2f %.2f)\n", plain.weakest_sigma,
                plain.weakest_direction[0], plain.weakest_direction[1], plain.weakest_direction[2]);
    // A checkerboard painted on it constrains more, but one wall at one depth cannot tell a shift from a turn.
    const auto checks = [](float up, float right) {
        return (static_cast<int>(std::floor(up / 0.1f)) + static_cast<int>(std::floor(right / 0.1f))) % 2 ? 0.8f : 0.2f;
    };
    const CameraCalibrationResult board = calibrate_camera({painted_wall(robot.camera, truth, checks)}, robot.camera, truth);
    const Eigen::Matrix<double, 6, 1>& w = board.weakest_direction;
    std::printf("a checkered wall: the weakest direction's sigma %.3g m, along (%.2f %.2f %.2f | %.2f %.2f %.2f)\n",
                board.weakest_sigma, w[0], w[1], w[2], w[3], w[4], w[5]);
    EXPECT_FALSE(constrained(board));
    EXPECT_GT(w.head<3>().norm(), 0.2);  // a shift and a turn together
    EXPECT_GT(w.tail<3>().norm(), 0.2);
}

}  // namespace
}  // namespace nbv
