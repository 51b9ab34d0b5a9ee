// The ROS 1 bridge's scanner: RosScanner assembles the depth image from `station sim-robot
// --ros`'s RoSi (LaserScan lines and the unit's JointState, another process): its cells are the
// world seen from where the robot stands, along their own angles, within the sensor's noise; a
// scanner that sends nothing ends the image as a Timeout with the words. RosCamera takes its
// camera's image and CameraInfo: the picture the simulator's camera takes there.
#include <gtest/gtest.h>

#include <cmath>

#include "nbv/drivers/ros/ros_camera.hpp"
#include "nbv/drivers/ros/ros_cloud_scanner.hpp"
#include "nbv/drivers/ros/ros_scanner.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/sim/ray_caster.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/robot_description.hpp"
#include "ros_master.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

namespace fs = std::filesystem;

/// The share of `image`'s valid cells within 3 cm of the two-room world along their angles (and
/// with its remission within 0.01), seen from the robot at (2, 2, 30 deg) with `mount`; every row
/// must hold a cell.
std::pair<double, double> world_agreement(const DepthImage& image, const Eigen::Isometry3d& mount, int* valid_cells) {
    drivers::WorldOptions options;
    options.start_xy = Eigen::Vector2d(2.0, 2.0);  // the floor under the robot, as the station finds it
    const drivers::WorldMesh world = drivers::load_world(testing::two_rooms_world_file(), options);
    const drivers::RayCaster caster(world);
    const Eigen::Isometry3d T = Pose2{2.0, 2.0, deg_to_rad(30.0)}.to_isometry(world.floor_z()) * mount;
    int valid = 0, within = 0, remission = 0;
    for (int i = 0; i < image.size(); ++i) {
        if (!image.valid(i)) continue;
        ++valid;
        const Eigen::Vector3d d = T.linear() * rosi_direction(image.alpha_rad[i], image.beta_rad[i]);
        const auto hit = caster.cast(T.translation().cast<float>(), d.cast<float>(), 8.5f);
        within += hit && std::abs(hit->distance_m - image.range_m[i]) < 0.03;  // 3 sigma of the range noise
        remission += hit && std::abs(caster.remission(*hit) - image.remission[i]) < 0.01f;
    }
    int empty_rows = 0;
    for (int row = 0; row < image.rows; ++row) {
        bool any = false;
        for (int c = 0; c < image.cols; ++c) any = any || image.valid(row * image.cols + c);
        empty_rows += !any;
    }
    EXPECT_EQ(empty_rows, 0);  // every row's line came
    *valid_cells = valid;
    return {static_cast<double>(within) / std::max(valid, 1), static_cast<double>(remission) / std::max(valid, 1)};
}

TEST(RosScanner, AnImageFromTheSimulatedRosRobotIsTheWorldSeenAtItsCellsAngles) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-scanner");
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,30"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    drivers::RosScanner scanner(drivers::RosNode::start("nbv_tests"), {});
    const Acquisition a = scanner.acquire();
    ASSERT_TRUE(a.ok()) << a.detail << "\n" << testing::read_file(dir / "sim-robot.log");
    EXPECT_EQ(a.image.rows, 180);
    EXPECT_EQ(a.image.cols, 180);
    EXPECT_EQ(scanner.lines_refused(), 0);

    // The world as the robot's scanner sees it from the start pose (the robot does not move).
    int valid = 0;
    const auto [within, remission] = world_agreement(a.image, RobotDescription{}.T_robot_scanner, &valid);
    std::printf("ROS RoSi image: %d valid cells, %.2f%% within 3 cm of the world along their angles, %.2f%% with its remission\n",
                valid, 100.0 * within, 100.0 * remission);
    EXPECT_GT(valid, 25000);  // of 32400: a closed room, the door's view beyond the range aside
    EXPECT_GE(within, 0.99);
    EXPECT_GE(remission, 0.97);

    // The robot gone: the next image finds no lines and says so.
    EXPECT_EQ(robot.stop(), 0);
    drivers::RosScannerConfig quick;
    quick.image_timeout_s = 1.0;
    drivers::RosScanner silent(drivers::RosNode::start("nbv_tests"), quick);
    const Acquisition none = silent.acquire();
    EXPECT_EQ(none.status, DeviceStatus::Timeout);
    EXPECT_NE(none.detail.find("no half turn within 1 s (0 lines"), std::string::npos) << none.detail;
}

// The same RoSi read from tf, as from a robot's URDF: the laser frame's pose in base_link at each
// line's time gives the unit's turn, and the scanner's and camera's mounts are the robot's.
TEST(RosScanner, FromTfTheTurnAndTheMountsAreTheRobots) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-scanner-tf");
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,30"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    drivers::RosScannerConfig config;
    config.angle_source = drivers::RosiAngleSource::Tf;
    drivers::RosScanner scanner(drivers::RosNode::start("nbv_tests"), config);
    const RobotDescription robot_file;
    const Eigen::Isometry3d mount = scanner.mount_from_tf(10.0);
    EXPECT_TRUE(mount.isApprox(robot_file.T_robot_scanner, 1e-6)) << mount.matrix();
    const std::optional<Eigen::Isometry3d> camera = scanner.in_scanner_frame("camera", 2.0);
    ASSERT_TRUE(camera);
    EXPECT_TRUE(camera->isApprox(robot_file.T_scanner_camera, 1e-6)) << camera->matrix();

    const Acquisition a = scanner.acquire();
    ASSERT_TRUE(a.ok()) << a.detail << "\n" << testing::read_file(dir / "sim-robot.log");
    EXPECT_EQ(scanner.lines_refused(), 0);
    int valid = 0;
    const auto [within, remission] = world_agreement(a.image, mount, &valid);
    std::printf("ROS RoSi image from tf: %d valid cells, %.2f%% within 3 cm of the world along their angles\n", valid, 100.0 * within);
    EXPECT_GT(valid, 25000);
    EXPECT_GE(within, 0.99);
    EXPECT_GE(remission, 0.97);
}

// The same RoSi as an assembler's sweeps (PointCloud2 in base_link, a half turn each): the
// image made of the first whole sweep after the request holds the world as the lines' does.
TEST(RosCloudScanner, ASweepIsTheWorldSeenFromTheScanner) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-cloud");
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,30"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    const Eigen::Isometry3d mount = RobotDescription{}.T_robot_scanner;
    drivers::RosCloudScanner scanner(drivers::RosNode::start("nbv_tests"), {}, mount);
    const Acquisition a = scanner.acquire();
    ASSERT_TRUE(a.ok()) << a.detail << "\n" << testing::read_file(dir / "sim-robot.log");
    const CloudImageReport report = scanner.last_report();
    int valid = 0;
    const auto [within, remission] = world_agreement(a.image, mount, &valid);
    std::printf("ROS sweep image: %d points, %d cells (%d points behind the scanner), %.2f%% within 3 cm of the world\n",
                report.points, report.cells, report.behind, 100.0 * within);
    EXPECT_GT(valid, 25000);  // of 32400
    EXPECT_GE(within, 0.99);
    EXPECT_GE(remission, 0.97);

    // A topic without sweeps: the image times out and says so.
    drivers::RosCloudScannerConfig quick;
    quick.cloud_topic = "no_cloud", quick.image_timeout_s = 1.0;
    drivers::RosCloudScanner silent(drivers::RosNode::start("nbv_tests"), quick, mount);
    const Acquisition none = silent.acquire();
    EXPECT_EQ(none.status, DeviceStatus::Timeout);
    EXPECT_NE(none.detail.find("no whole sweep within"), std::string::npos) << none.detail;
}

TEST(RosCamera, TakesTheSimulatedRosRobotsPictureWithItsIntrinsics) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-camera");
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,30"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    drivers::RosCamera camera(drivers::RosNode::start("nbv_tests"), {});
    const std::optional<PinholeCamera> pinhole = camera.wait_for_info(20.0);
    ASSERT_TRUE(pinhole) << testing::read_file(dir / "sim-robot.log");
    const RobotDescription robot_description;
    EXPECT_EQ(pinhole->width_px, robot_description.camera.width_px);
    EXPECT_NEAR(pinhole->fx_px, robot_description.camera.fx_px, 1e-9);
    EXPECT_NEAR(pinhole->cy_px, robot_description.camera.cy_px, 1e-9);
    const RgbImage picture = camera.capture();
    ASSERT_FALSE(picture.empty()) << camera.last_error();
    // The simulator's own camera at the same place (another seed of pixel noise).
    drivers::WorldOptions options;
    options.start_xy = Eigen::Vector2d(2.0, 2.0);
    const drivers::WorldMesh world = drivers::load_world(testing::two_rooms_world_file(), options);
    drivers::SimulatedRobot sim(world, {2.0, 2.0, deg_to_rad(30.0)}, robot_description, drivers::simulation_for(robot_description, 9));
    const RgbImage truth = sim.camera().capture();
    ASSERT_EQ(picture.rgb.size(), truth.rgb.size());
    double difference = 0.0;
    for (std::size_t i = 0; i < truth.rgb.size(); ++i) difference += std::abs(int(picture.rgb[i]) - int(truth.rgb[i]));
    difference /= static_cast<double>(truth.rgb.size());
    std::printf("ROS camera: %d x %d, mean difference from the simulator's picture %.2f of 255\n", picture.width,
                picture.height, difference);
    EXPECT_LT(difference, 4.0);  // two draws of 2/255 pixel noise

    // Taken as a raw camera: undistorted by its CameraInfo (a plumb_bob of zeros), the same picture.
    drivers::RosCameraConfig raw_config;
    raw_config.raw = true;
    drivers::RosCamera raw(drivers::RosNode::start("nbv_tests"), raw_config);
    ASSERT_TRUE(raw.wait_for_info(20.0));
    const RgbImage undistorted = raw.capture();
    ASSERT_EQ(undistorted.rgb.size(), truth.rgb.size()) << raw.last_error();
    double raw_difference = 0.0;
    for (std::size_t i = 0; i < truth.rgb.size(); ++i) raw_difference += std::abs(int(undistorted.rgb[i]) - int(truth.rgb[i]));
    EXPECT_LT(raw_difference / static_cast<double>(truth.rgb.size()), 4.0);

    EXPECT_EQ(robot.stop(), 0);
    drivers::RosCameraConfig quick;
    quick.frame_timeout_s = 0.5;
    drivers::RosCamera silent(drivers::RosNode::start("nbv_tests"), quick);
    EXPECT_TRUE(silent.capture().empty());
    EXPECT_NE(silent.last_error().find("no image on camera/image_rect_color"), std::string::npos) << silent.last_error();
}

}  // namespace
}  // namespace nbv
