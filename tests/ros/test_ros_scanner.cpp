// The ROS 1 bridge's scanner: RosScanner assembles the depth image from `station sim-robot
// --ros`'s RoSi (LaserScan lines and the unit's JointState, another process): its cells are the
// world seen from where the robot stands, along their own angles, within the sensor's noise; a
// scanner that sends nothing ends the image as a Timeout with the words.
#include <gtest/gtest.h>

#include <cmath>

#include "nbv/drivers/ros/ros_scanner.hpp"
#include "nbv/drivers/sim/ray_caster.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/robot_description.hpp"
#include "ros_master.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

namespace fs = std::filesystem;

fs::path two_rooms() { return fs::path(NBV_ASSETS_DIR_FOR_TESTS).parent_path() / "tests" / "data" / "worlds" / "two_rooms.obj"; }

TEST(RosScanner, AnImageFromTheSimulatedRosRobotIsTheWorldSeenAtItsCellsAngles) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-scanner");
    testing::StationProcess robot({"sim-robot", "--ros", "--world", two_rooms().string(), "--start", "2,2,30"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    drivers::RosScanner scanner(drivers::RosNode::start("nbv_test_scanner"), {});
    const Acquisition a = scanner.acquire();
    ASSERT_TRUE(a.ok()) << a.detail << "\n" << testing::read_file(dir / "sim-robot.log");
    EXPECT_EQ(a.image.rows, 180);
    EXPECT_EQ(a.image.cols, 180);
    EXPECT_EQ(scanner.lines_refused(), 0);

    // The world as the robot's scanner sees it from the start pose (the robot does not move).
    drivers::WorldOptions options;
    options.start_xy = Eigen::Vector2d(2.0, 2.0);  // the floor under the robot, as the station finds it
    const drivers::WorldMesh world = drivers::load_world(two_rooms(), options);
    const drivers::RayCaster caster(world);
    const Eigen::Isometry3d T = Pose2{2.0, 2.0, deg_to_rad(30.0)}.to_isometry(world.floor_z()) * RobotDescription{}.T_robot_scanner;
    int valid = 0, within = 0, remission = 0;
    for (int i = 0; i < a.image.size(); ++i) {
        if (!a.image.valid(i)) continue;
        ++valid;
        const Eigen::Vector3d d = T.linear() * rosi_direction(a.image.alpha_rad[i], a.image.beta_rad[i]);
        const auto hit = caster.cast(T.translation().cast<float>(), d.cast<float>(), 8.5f);
        within += hit && std::abs(hit->distance_m - a.image.range_m[i]) < 0.03;  // 3 sigma of the range noise
        remission += hit && std::abs(caster.remission(*hit) - a.image.remission[i]) < 0.01f;
    }
    std::printf("ROS RoSi image: %d valid cells, %.2f%% within 3 cm of the world along their angles, %.2f%% with its remission\n",
                valid, 100.0 * within / valid, 100.0 * remission / valid);
    EXPECT_GT(valid, 25000);  // of 32400: a closed room, the door's view beyond the range aside
    EXPECT_GE(within, 0.99 * valid);
    EXPECT_GE(remission, 0.97 * valid);

    // The robot gone: the next image finds no lines and says so.
    EXPECT_EQ(robot.stop(), 0);
    drivers::RosScannerConfig quick;
    quick.image_timeout_s = 1.0;
    drivers::RosScanner silent(drivers::RosNode::start("nbv_test_scanner"), quick);
    const Acquisition none = silent.acquire();
    EXPECT_EQ(none.status, DeviceStatus::Timeout);
    EXPECT_NE(none.detail.find("no half turn within 1 s (0 lines"), std::string::npos) << none.detail;
}

}  // namespace
}  // namespace nbv
