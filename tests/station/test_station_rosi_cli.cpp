// `station calibrate-rosi` and `station scan --devices` on a simulated RoSi on ptys: the robot file
// names the devices, the calibration is written and then used, the camera device colours the
// scan, bad files and ports refused.
#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "nbv/drivers/camera/camera_intrinsics.hpp"
#include "nbv/drivers/io/recorded_scans.hpp"
#include "nbv/drivers/io/rosi_files.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "pty_rosi.hpp"
#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

using testing::CliRun;
using testing::station;
double deg(double d) { return d * std::numbers::pi / 180.0; }

/// A robot file whose rosi: section names the devices' ptys and `calibration`.
std::filesystem::path robot_file(const std::filesystem::path& dir, const testing::PtyRosi& devices,
                                 const std::string& calibration = "rosi-mount.yaml") {
    const std::filesystem::path path = dir / "robot.yaml";
    std::ofstream(path) << "name: \"rosi-on-ptys\"\n"
                           "rosi:\n"
                           "  lms:\n"
                           "    port: \"" << devices.lms->line_path() << "\"\n"
                           "    baud: 500000\n"
                           "    resolution_deg: 1\n"
                           "  unit:\n"
                           "    port: \"" << devices.unit.line_path() << "\"\n"
                           "    kind: encoder\n"
                           "  beta_step_deg: 1\n"
                           "  calibration_file: " << calibration << "\n";
    return path;
}

Eigen::Isometry3d scanner_at(const Pose2& pose) { return pose.to_isometry() * RobotDescription{}.T_robot_scanner; }

TEST(StationRosi, CalibratesFromAFullTurnThenScansWithTheCalibration) {
    const std::filesystem::path dir = testing::temp_dir("rosi-cli");
    // A room corner seen from 1.2 m: the mount's errors as a real one would have them.
    const drivers::WorldMesh room = testing::box_room(4.0f, 3.5f, 2.6f);
    RosiMount truth;
    truth.alpha_zero_rad = deg(0.3), truth.tilt_rad = deg(-0.4), truth.offset_x_m = 0.01, truth.offset_y_m = 0.018;
    drivers::SimRotationUnitConfig uc;
    uc.turn_period_s = 4.8;  // 1 deg lines at 75 Hz: one per degree
    testing::PtyRosi devices(room, scanner_at({1.4, 1.3, deg(30)}), truth, 100, uc);
    const std::filesystem::path robot = robot_file(dir, devices);

    const CliRun cal = station("calibrate-rosi --robot " + robot.string());
    ASSERT_EQ(cal.exit_code, 0) << cal.output;
    EXPECT_NE(cal.output.find("wrote"), std::string::npos) << cal.output;
    const RosiMount found = drivers::read_rosi_calibration(dir / "rosi-mount.yaml");
    EXPECT_NEAR(found.alpha_zero_rad, truth.alpha_zero_rad, deg(0.05));
    EXPECT_NEAR(found.tilt_rad, truth.tilt_rad, deg(0.05));
    EXPECT_NEAR(found.offset_x_m, truth.offset_x_m, 0.003);
    EXPECT_NEAR(found.offset_y_m, truth.offset_y_m, 0.003);

    // The calibrated image's points lie on the room's walls, floor and ceiling; without the
    // calibration they miss them by the mount's errors.
    const auto scan_near_walls = [&](const std::filesystem::path& robot_path, const std::string& name) {
        const std::filesystem::path out = dir / name;
        const CliRun scan = station("scan --robot " + robot_path.string() + " --devices --pose 1.4,1.3,30 --out " + out.string());
        EXPECT_EQ(scan.exit_code, 0) << scan.output;
        EXPECT_NE(scan.output.find("180 x 180 = 32400 beams, from the robot's RoSi devices"), std::string::npos) << scan.output;
        if (scan.exit_code != 0) return 0.0;
        const drivers::RecordedScan file = drivers::read_ply(out);
        const Eigen::Isometry3f T = file.T_map_scan.value_or(Eigen::Isometry3d::Identity()).cast<float>();
        int near = 0;
        for (const Eigen::Vector3f& q : file.points) {
            const Eigen::Vector3f p = T * q;
            const float d = std::min({std::abs(p.x()), std::abs(p.x() - 4.0f), std::abs(p.y()), std::abs(p.y() - 3.5f),
                                      std::abs(p.z()), std::abs(p.z() - 2.6f)});
            near += d < 0.01f;
        }
        EXPECT_GT(file.points.size(), 20000u);
        return file.points.empty() ? 0.0 : static_cast<double>(near) / file.points.size();
    };
    const double calibrated = scan_near_walls(robot, "calibrated.ply");
    const double uncalibrated = scan_near_walls(robot_file(dir, devices, "no-such-calibration.yaml"), "uncalibrated.ply");
    std::printf("points within 1 cm of the room: %.1f%% calibrated, %.1f%% with the ideal mount\n", 100 * calibrated,
                100 * uncalibrated);
    EXPECT_GT(calibrated, 0.96);
    EXPECT_LT(uncalibrated, calibrated - 0.1);
}

TEST(StationRosi, ATurnThatSeesTooFewPlanesWritesNoCalibration) {
    // Open ground: the floor is the only plane in range, which cannot tell the mount's errors apart.
    const std::filesystem::path dir = testing::temp_dir("rosi-cli-few-planes");
    drivers::WorldMesh ground;
    ground.materials = {{"floor", {0.5f, 0.5f, 0.5f}, {}, {}}};
    ground.add_quad({-20, -20, 0}, {20, -20, 0}, {20, 20, 0}, {-20, 20, 0}, 0, 1.0f);
    drivers::SimRotationUnitConfig uc;
    uc.turn_period_s = 4.8;
    testing::PtyRosi devices(ground, scanner_at({0.0, 0.0, 0.0}), RosiMount{}, 100, uc);
    const std::filesystem::path robot = robot_file(dir, devices);
    const CliRun cal = station("calibrate-rosi --robot " + robot.string());
    EXPECT_EQ(cal.exit_code, 1) << cal.output;
    EXPECT_NE(cal.output.find("no calibration: too few planes"), std::string::npos) << cal.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "rosi-mount.yaml"));
}

TEST(StationRosi, ADeviceScanIsColouredByTheRobotsCameraDevice) {
    const std::filesystem::path dir = testing::temp_dir("rosi-camera-cli");
    const drivers::WorldMesh room = testing::box_room(4.0f, 3.5f, 2.6f);
    const Pose2 pose{1.4, 1.3, deg(30)};
    drivers::SimRotationUnitConfig uc;
    uc.turn_period_s = 4.8;
    testing::PtyRosi devices(room, scanner_at(pose), RosiMount{}, 100, uc);
    // The camera: a recorded sequence of what the simulated camera sees there, and its intrinsics.
    const RobotDescription robot;
    drivers::SimulatedRobot sim(room, pose, robot);
    const RgbImage seen = sim.camera().capture();
    cv::Mat bgr;
    cv::cvtColor(cv::Mat(seen.height, seen.width, CV_8UC3, const_cast<std::uint8_t*>(seen.rgb.data())), bgr, cv::COLOR_RGB2BGR);
    cv::imwrite((dir / "frame0.png").string(), bgr);
    drivers::write_camera_intrinsics(dir / "intrinsics.yaml", {robot.camera, {}}, 0.0);
    const std::filesystem::path robot_path = robot_file(dir, devices);
    std::ofstream(robot_path, std::ios::app) << "camera_device:\n  source: frame%d.png\n  intrinsics_file: intrinsics.yaml\n";

    const std::filesystem::path out = dir / "scan.ply", image = dir / "camera.png";
    const CliRun scan = station("scan --robot " + robot_path.string() + " --devices --pose 1.4,1.3,30 --camera-out " +
                                image.string() + " --out " + out.string());
    ASSERT_EQ(scan.exit_code, 0) << scan.output;
    const std::size_t at = scan.output.find("camera-colored: ");
    ASSERT_NE(at, std::string::npos) << scan.output;
    const double share = std::stod(scan.output.substr(scan.output.find('(', at) + 1));
    std::printf("a device scan coloured by the camera device: %.1f%% of its points\n", share);
    EXPECT_GT(share, 20.0) << scan.output;  // the camera's 640 x 480 view of the half turn
    EXPECT_TRUE(std::filesystem::exists(image));

    // --camera-out without a camera device is refused before anything is taken.
    const std::filesystem::path plain = robot_file(dir, devices);
    const CliRun bad = station("scan --robot " + plain.string() + " --devices --camera-out " + image.string() + " --out " + out.string());
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.output.find("names no camera_device"), std::string::npos) << bad.output;
}

TEST(StationRosi, RobotsWithoutDevicesBadSectionsAndMissingPortsAreRefusedByName) {
    const std::filesystem::path dir = testing::temp_dir("rosi-cli-bad");
    const std::string builtin = std::string(NBV_ASSETS_DIR_FOR_TESTS) + "/robots/research-0.55m.yaml";
    CliRun r = station("scan --robot " + builtin + " --devices --out " + (dir / "a.ply").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("no rosi: section"), std::string::npos) << r.output;

    const std::filesystem::path bad = dir / "bad.yaml";
    std::ofstream(bad) << "rosi:\n  lms:\n    port: /dev/nbv-no-such-port\n    baud: 500000\n  unit:\n"
                          "    port: /dev/nbv-no-such-unit\n  beta_step_deg: 0.7\n";
    r = station("calibrate-rosi --robot " + bad.string() + " --out " + (dir / "m.yaml").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("'rosi.beta_step_deg' must divide 180"), std::string::npos) << r.output;

    std::ofstream(bad) << "rosi:\n  lms:\n    port: /dev/nbv-no-such-port\n    baud: 500000\n  unit:\n"
                          "    port: /dev/nbv-no-such-unit\n    kind: wobbly\n";
    r = station("scan --robot " + bad.string() + " --devices --out " + (dir / "a.ply").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("'rosi.unit.kind' must be encoder"), std::string::npos) << r.output;

    std::ofstream(bad) << "rosi:\n  lms:\n    port: /dev/nbv-no-such-port\n  unit:\n    port: /dev/nbv-no-such-unit\n";
    r = station("scan --robot " + bad.string() + " --devices --out " + (dir / "a.ply").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("/dev/nbv-no-such-port"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "a.ply"));

    // A calibration file with a typo is refused by key.
    std::ofstream(dir / "typo.yaml") << "tilt_degs: 0.1\n";
    std::ofstream(bad) << "rosi:\n  lms:\n    port: /dev/x\n  unit:\n    port: /dev/y\n  calibration_file: typo.yaml\n";
    r = station("scan --robot " + bad.string() + " --devices --out " + (dir / "a.ply").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("'tilt_degs' is not a RoSi calibration key"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nbv
