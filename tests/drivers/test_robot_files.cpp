// Robot files: the shipped files read to what they say, a robot written and read back is the
// same robot, and every bad value is refused naming the file and the key.
#include <gtest/gtest.h>

#include <fstream>

#include "nbv/drivers/io/base_device_files.hpp"
#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

const std::filesystem::path kRobots = std::filesystem::path(NBV_ASSETS_DIR_FOR_TESTS) / "robots";

void expect_same(const RobotDescription& a, const RobotDescription& b) {
    EXPECT_EQ(a.name, b.name);
    EXPECT_NEAR(a.footprint_radius_m, b.footprint_radius_m, 1e-9);
    ASSERT_EQ(a.footprint_polygon_m.size(), b.footprint_polygon_m.size());
    for (std::size_t i = 0; i < a.footprint_polygon_m.size(); ++i) {
        EXPECT_TRUE(a.footprint_polygon_m[i].isApprox(b.footprint_polygon_m[i], 1e-9));
    }
    EXPECT_NEAR(a.height_m, b.height_m, 1e-9);
    EXPECT_NEAR(a.step_height_m, b.step_height_m, 1e-9);
    ASSERT_EQ(a.body_robot.size(), b.body_robot.size());
    for (std::size_t i = 0; i < a.body_robot.size(); ++i) {
        EXPECT_TRUE(a.body_robot[i].min.isApprox(b.body_robot[i].min, 1e-9));
        EXPECT_TRUE(a.body_robot[i].max.isApprox(b.body_robot[i].max, 1e-9));
    }
    EXPECT_TRUE(a.T_robot_scanner.matrix().isApprox(b.T_robot_scanner.matrix(), 1e-7));
    EXPECT_TRUE(a.T_scanner_camera.matrix().isApprox(b.T_scanner_camera.matrix(), 1e-7));
    EXPECT_EQ(a.camera.width_px, b.camera.width_px);
    EXPECT_NEAR(a.camera.fx_px, b.camera.fx_px, 1e-9);
    EXPECT_NEAR(a.camera.cy_px, b.camera.cy_px, 1e-9);
    EXPECT_NEAR(a.max_speed_mps, b.max_speed_mps, 1e-9);
    EXPECT_NEAR(a.max_turn_rate_rad_s, b.max_turn_rate_rad_s, 1e-7);
    EXPECT_NEAR(a.odometry.distance_sigma_per_m, b.odometry.distance_sigma_per_m, 1e-9);
    EXPECT_NEAR(a.odometry.heading_sigma_rad_per_m, b.odometry.heading_sigma_rad_per_m, 1e-9);
    EXPECT_NEAR(a.odometry.turn_sigma_per_rad, b.odometry.turn_sigma_per_rad, 1e-9);
    EXPECT_NEAR(a.image_time_s, b.image_time_s, 1e-9);
}

void expect_body_within_footprint(const RobotDescription& r) {
    for (const AxisBox& b : r.body_robot) {
        for (const double x : {b.min.x(), b.max.x()})
            for (const double y : {b.min.y(), b.max.y()}) EXPECT_LE(std::hypot(x, y), r.footprint_radius_m) << r.name;
    }
}

TEST(RobotFiles, TheShippedResearchPlatformIsTheDefaultRobot) {
    const RobotDescription r = read_robot_file(kRobots / "research-0.55m.yaml");
    expect_same(r, RobotDescription{});
    EXPECT_NEAR(2 * r.footprint_radius_m, 0.55, 1e-9);
    expect_body_within_footprint(r);
}

TEST(RobotFiles, TheSuitesNoisyOdometryRobotIsTheDefaultWithTwiceItsOdometryNoise) {
    const RobotDescription noisy = read_robot_file(kRobots / "research-0.55m-2x-odometry.yaml");
    RobotDescription expected;
    expected.name = "research-0.55m-2x-odometry";
    expected.odometry.distance_sigma_per_m *= 2;
    expected.odometry.heading_sigma_rad_per_m *= 2;
    expected.odometry.turn_sigma_per_rad *= 2;
    expect_same(noisy, expected);
}

TEST(RobotFiles, ThePapersPlatformIsWiderAndItsBodyFitsItsFootprint) {
    const RobotDescription r = read_robot_file(kRobots / "rosete-0.8m.yaml");
    EXPECT_NEAR(2 * r.footprint_radius_m, 0.8, 1e-9);
    EXPECT_NEAR(r.max_speed_mps, 1.5, 1e-9);
    expect_body_within_footprint(r);
}

TEST(RobotFiles, ARobotWrittenAndReadBackIsTheSameRobot) {
    RobotDescription r;
    r.name = "tilted";
    r.footprint_polygon_m = {{0.3, -0.2}, {0.3, 0.2}, {-0.25, 0.2}, {-0.25, -0.2}};
    r.footprint_radius_m = std::hypot(0.3, 0.2);
    r.height_m = 1.3;
    r.step_height_m = 0.04;
    r.body_robot = {{{-0.2, -0.15, 0.1}, {0.25, 0.15, 0.5}}};
    r.T_robot_scanner.linear() = Eigen::AngleAxisd(deg_to_rad(2.0), Eigen::Vector3d::UnitY()) * scanner_axes_in_robot();
    r.T_robot_scanner.translation() = Eigen::Vector3d(0.05, 0.01, 1.1);
    r.camera.width_px = 1280;
    r.camera.fx_px = 900.5;
    r.max_speed_mps = 0.8;
    r.max_turn_rate_rad_s = 1.5;
    r.odometry.heading_sigma_rad_per_m = deg_to_rad(2.5);
    r.image_time_s = 4.5;
    const auto file = testing::temp_dir("robot_files") / "robot.yaml";
    write_file_atomically(file, robot_file_text(r));
    expect_same(read_robot_file(file), r);
}

std::string refusal(const std::string& text) {
    try {
        parse_robot_file(text, "robot.yaml");
    } catch (const FileError& e) {
        return e.what();
    }
    return "accepted";
}

TEST(RobotFiles, BadValuesAreRefusedNamingTheFileAndTheKey) {
    EXPECT_NE(refusal("footprint_radious_m: 0.3\n").find("'footprint_radious_m' is not a robot file key"),
              std::string::npos);
    EXPECT_NE(refusal("footprint_radius_m: 5\n").find("'footprint_radius_m' must be in [0.1, 2], not 5"),
              std::string::npos);
    EXPECT_NE(refusal("footprint_radius_m: wide\n").find("must be a number"), std::string::npos);
    EXPECT_NE(refusal("height_m: 0.5\nstep_height_m: 0.6\n").find("'step_height_m' must be in"), std::string::npos);
    EXPECT_NE(refusal("footprint_radius_m: 0.3\nfootprint_polygon_m: [[1, 0], [0, 1], [-1, 0]]\n").find("exclude"),
              std::string::npos);
    EXPECT_NE(refusal("scanner:\n  position_m: [0, 0]\n").find("'scanner.position_m' must be a list of 3"),
              std::string::npos);
    EXPECT_NE(refusal("scanner:\n  height_m: 1\n").find("'scanner.height_m' is not a robot file key"), std::string::npos);
    EXPECT_NE(refusal("body_boxes_m:\n  - [0, 0, 0, -1, 1, 1]\n").find("x0 < x1"), std::string::npos);
    EXPECT_NE(refusal("base:\n  max_speed_mps: 0\n").find("'base.max_speed_mps'"), std::string::npos);
    // The YAML itself: the line is named.
    EXPECT_NE(refusal("height_m: 1\n\theight_m: 2\n").find("robot.yaml:2: a tab"), std::string::npos);
    EXPECT_NE(refusal("height_m: 1\nheight_m: 2\n").find("robot.yaml:2: duplicate key 'height_m'"), std::string::npos);
    EXPECT_NE(refusal("scanner:\n  position_m: [0, 0, 1\n").find("robot.yaml:2:"), std::string::npos);
    EXPECT_NE(refusal("base: &anchor\n").find("unsupported YAML"), std::string::npos);
    EXPECT_NE(refusal("height_m: 1\n   step_height_m: 0.1\n").find("robot.yaml:2: unexpected indentation"),
              std::string::npos);
    EXPECT_EQ(refusal("# only the defaults\nname: 'quoted name'  # a comment\n"), "accepted");
    EXPECT_THROW(read_robot_file("/no/such/robot.yaml"), FileError);
    EXPECT_THROW(read_robot_file(kRobots), FileError);  // a folder
}

TEST(RobotFiles, TheBaseDeviceSectionNamesTheSerialBaseAndIsCheckedByKey) {
    const std::filesystem::path dir = testing::temp_dir("robot-base-device"), file = dir / "robot.yaml";
    std::ofstream(file) << "base:\n  max_speed_mps: 0.6\nbase_device:\n  port: /dev/ttyUSB3\n  baud: 57600\n"
                           "  answer_margin_s: 4\n";
    const RobotDescription robot = read_robot_file(file);  // the robot file reads with it
    const std::optional<RobotBaseDevice> device = read_robot_base_device(file);
    ASSERT_TRUE(device);
    EXPECT_EQ(device->port, "/dev/ttyUSB3");
    EXPECT_EQ(device->baud, 57600);
    const LineBaseConfig c = line_base_config(*device, robot, {1.0, 2.0, 0.5});
    EXPECT_EQ(c.port, "/dev/ttyUSB3");
    EXPECT_NEAR(c.max_speed_mps, 0.6, 1e-12);  // the robot's own speed bounds a motion's wait
    EXPECT_NEAR(c.answer_margin_s, 4.0, 1e-12);
    EXPECT_NEAR(c.start.x_m, 1.0, 1e-12);
    EXPECT_FALSE(read_robot_base_device(kRobots / "research-0.55m.yaml"));  // none named
    const auto refused = [&](const std::string& section) {
        std::ofstream(file) << section;
        try {
            read_robot_base_device(file);
        } catch (const FileError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_NE(refused("base_device:\n  baud: 115200\n").find("'base_device.port' is needed"), std::string::npos);
    EXPECT_NE(refused("base_device:\n  port: /dev/x\n  baud: 14400\n").find("'base_device.baud' must be 9600"), std::string::npos);
    EXPECT_NE(refused("base_device:\n  port: /dev/x\n  speed: 1\n").find("'base_device.speed' is not a robot file key"),
              std::string::npos);
    EXPECT_NE(refused("base_device: /dev/x\n").find("'base_device' must be a mapping"), std::string::npos);
}

}  // namespace
}  // namespace nbv::drivers
