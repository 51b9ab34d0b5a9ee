// `station calibrate` on scan and image pairs that `station scan` wrote, from a robot file whose
// camera mount is off; `station calibrate-intrinsics` refusing what it cannot use.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "nbv/drivers/io/robot_files.hpp"
#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

using testing::CliRun;
using testing::station;

TEST(StationCamera, CalibrateFindsTheCameraMountFromScanAndImagePairs) {
    const std::filesystem::path dir = testing::temp_dir("camera-cli");
    // Textured corners of room A at several depths (as CameraCalibration's views).
    const std::vector<std::string> poses = {"1.6,4.1,180", "1.8,3.0,150", "1.6,5.6,150", "4.0,5.0,-150"};
    std::string pairs;
    for (std::size_t k = 0; k < poses.size(); ++k) {
        const std::string scan = (dir / ("scan" + std::to_string(k) + ".ply")).string();
        const std::string image = (dir / ("camera" + std::to_string(k) + ".png")).string();
        const CliRun r = station("scan --pose=" + poses[k] + " --seed " + std::to_string(100 + k) +
                                 " --frame sensor --camera-out " + image + " --out " + scan);
        ASSERT_EQ(r.exit_code, 0) << r.output;
        pairs += " --pair " + scan + "," + image;
    }
    const RobotDescription truth = drivers::read_robot_file(std::string(NBV_ASSETS_DIR_FOR_TESTS) + "/robots/research-0.55m.yaml");
    // The robot file with the camera 2.5 cm and 1.5 deg off.
    RobotDescription off = truth;
    off.T_scanner_camera.translation() += Eigen::Vector3d(0.015, -0.015, 0.012);
    off.T_scanner_camera.linear() = Eigen::AngleAxisd(deg_to_rad(1.5), Eigen::Vector3d(1, 1, 0).normalized()) *
                                    truth.T_scanner_camera.linear();
    const std::filesystem::path robot = dir / "off.yaml";
    std::ofstream(robot) << drivers::robot_file_text(off);

    const std::filesystem::path out = dir / "camera.yaml";
    const CliRun cal = station("calibrate --robot " + robot.string() + pairs + " --out " + out.string());
    ASSERT_EQ(cal.exit_code, 0) << cal.output;
    EXPECT_NE(cal.output.find("camera:"), std::string::npos) << cal.output;
    // The section it wrote, in a robot file: the true mount.
    std::ofstream(dir / "calibrated.yaml") << "name: \"calibrated\"\n" << testing::read_file(out);
    const RobotDescription found = drivers::read_robot_file(dir / "calibrated.yaml");
    const double t_error = (found.T_scanner_camera.translation() - truth.T_scanner_camera.translation()).norm();
    const double r_error = Eigen::AngleAxisd(found.T_scanner_camera.linear().transpose() * truth.T_scanner_camera.linear()).angle();
    EXPECT_LT(t_error, 0.01) << cal.output;
    EXPECT_LT(rad_to_deg(r_error), 0.3) << cal.output;
    EXPECT_NE(cal.output.find("one sigma: "), std::string::npos) << cal.output;

    // The same views as a folder of pairs, from a guess given on the command line (2 cm and about
    // 0.8 deg off the truth).
    const std::filesystem::path views = dir / "views";
    std::filesystem::create_directories(views);
    for (std::size_t k = 0; k < poses.size(); ++k) {
        std::filesystem::copy_file(dir / ("scan" + std::to_string(k) + ".ply"), views / ("v" + std::to_string(k) + ".ply"));
        std::filesystem::copy_file(dir / ("camera" + std::to_string(k) + ".png"), views / ("v" + std::to_string(k) + ".png"));
    }
    const CliRun folder = station("calibrate --images " + views.string() + " --guess 0.135,0.025,0.032,0.5,-0.5,0.3 --out " +
                                  (dir / "camera2.yaml").string());
    ASSERT_EQ(folder.exit_code, 0) << folder.output;
    EXPECT_NE(folder.output.find("over 4 views"), std::string::npos) << folder.output;
    EXPECT_NE(folder.output.find("from the guess"), std::string::npos) << folder.output;
    std::ofstream(dir / "calibrated2.yaml") << "name: \"calibrated\"\n" << testing::read_file(dir / "camera2.yaml");
    const RobotDescription found2 = drivers::read_robot_file(dir / "calibrated2.yaml");
    EXPECT_LT((found2.T_scanner_camera.translation() - truth.T_scanner_camera.translation()).norm(), 0.01) << folder.output;

    // Pictures without any texture (a plain wall's): nothing constrains the mount; refused, no file.
    cv::imwrite((dir / "plain0.png").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(120)));
    const CliRun plain = station("calibrate --pair " + (dir / "scan0.ply").string() + "," + (dir / "plain0.png").string() + " --out " +
                                 (dir / "plain.yaml").string());
    EXPECT_EQ(plain.exit_code, 1) << plain.output;
    EXPECT_NE(plain.output.find("the views do not constrain the camera's mount"), std::string::npos) << plain.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "plain.yaml"));
    EXPECT_EQ(station("calibrate --guess 1,2,3").exit_code, 2);
    EXPECT_EQ(station("calibrate --images " + (dir / "nowhere").string()).exit_code, 2);

    // A scan in the world frame (nothing falls into the image), a missing image, an image of
    // another size: refused by name.
    const std::string world_scan = (dir / "world.ply").string();
    ASSERT_EQ(station("scan --pose 1.6,4.1,180 --out " + world_scan).exit_code, 0);
    CliRun bad = station("calibrate --robot " + robot.string() + " --pair " + world_scan + "," + (dir / "camera0.png").string());
    EXPECT_EQ(bad.exit_code, 1);
    EXPECT_NE(bad.output.find("are the scans in the scanner's frame"), std::string::npos) << bad.output;
    bad = station("calibrate --robot " + robot.string() + " --pair " + (dir / "scan0.ply").string() + "," + (dir / "none.png").string());
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.output.find("none.png: not a readable image"), std::string::npos) << bad.output;
    cv::imwrite((dir / "small.png").string(), cv::Mat(100, 100, CV_8UC1, cv::Scalar(7)));
    bad = station("calibrate --robot " + robot.string() + " --pair " + (dir / "scan0.ply").string() + "," + (dir / "small.png").string());
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.output.find("100 x 100, the robot's camera is 640 x 480"), std::string::npos) << bad.output;
}

// A mission keeps each image's camera picture beside it (images/NAME.jpg): `calibrate --session`
// finds the mount from them, from a robot file whose mount is off.
TEST(StationCamera, CalibrateReadsAnExploredSessionsPictures) {
    const std::filesystem::path dir = testing::temp_dir("camera-session"), session = dir / "session";
    ASSERT_EQ(station("explore --max-scans 4 --out " + session.string()).exit_code, 3);
    for (const char* name : {"scan000", "scan003"}) {
        const cv::Mat picture = cv::imread((session / "images" / (std::string(name) + ".jpg")).string());
        EXPECT_EQ(picture.cols, 640) << name;
        EXPECT_EQ(picture.rows, 480) << name;
    }
    const RobotDescription truth;
    RobotDescription off = truth;
    off.T_scanner_camera.translation() += Eigen::Vector3d(0.012, 0.01, -0.008);
    const std::filesystem::path robot = dir / "off.yaml";
    std::ofstream(robot) << drivers::robot_file_text(off);
    const std::filesystem::path out = dir / "camera.yaml";
    const CliRun cal = station("calibrate --session " + session.string() + " --robot " + robot.string() + " --out " + out.string());
    ASSERT_EQ(cal.exit_code, 0) << cal.output;
    EXPECT_NE(cal.output.find("over 4 views"), std::string::npos) << cal.output;
    std::ofstream(dir / "calibrated.yaml") << "name: \"calibrated\"\n" << testing::read_file(out);
    const RobotDescription found = drivers::read_robot_file(dir / "calibrated.yaml");
    EXPECT_LT((found.T_scanner_camera.translation() - truth.T_scanner_camera.translation()).norm(), 0.01) << cal.output;
}

TEST(StationCamera, CalibrateIntrinsicsRefusesABadBoardAndImagesWithoutOne) {
    const std::filesystem::path dir = testing::temp_dir("intrinsics-cli");
    for (int k = 0; k < 3; ++k) cv::imwrite((dir / ("grey" + std::to_string(k) + ".png")).string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(100)));
    CliRun r = station("calibrate-intrinsics --images " + dir.string() + " --board 9by6 --out " + (dir / "i.yaml").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("--board: inner corners as COLUMNSxROWS"), std::string::npos) << r.output;
    r = station("calibrate-intrinsics --images " + dir.string() + " --out " + (dir / "i.yaml").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("found in 0 of 3 images"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "i.yaml"));
}

}  // namespace
}  // namespace nbv
