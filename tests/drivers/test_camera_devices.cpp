// The real camera's side without a camera: intrinsics files, the chessboard calibration on
// rendered boards seen through a distorting lens, and VideoCamera on a recorded image sequence
// (the same VideoCapture path a V4L2 device takes) removing that distortion.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "nbv/drivers/camera/camera_intrinsics.hpp"
#include "nbv/drivers/camera/video_camera.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

const cv::Mat kK = (cv::Mat_<double>(3, 3) << 520.0, 0, 322.0, 0, 515.0, 238.0, 0, 0, 1);
const std::vector<double> kDistortion = {-0.12, 0.05, 0.0, 0.0, 0.0};

/// What the camera sees of a plane: `shade(x, y)` on the board plane (its z = 0) at T_camera_board,
/// through the distorting lens, 3 x 3 samples a pixel.
template <class Shade>
cv::Mat render(const Eigen::Isometry3d& T_camera_board, const std::vector<double>& distortion, Shade shade) {
    const int w = 640, h = 480, s = 3;
    std::vector<cv::Point2f> pixels;
    for (int v = 0; v < h * s; ++v) {
        for (int u = 0; u < w * s; ++u) pixels.emplace_back((u + 0.5f) / s - 0.5f, (v + 0.5f) / s - 0.5f);
    }
    std::vector<cv::Point2f> ideal;  // each sample's normalised ray
    cv::undistortPoints(pixels, ideal, kK, cv::Mat(distortion, true));
    const Eigen::Isometry3d T_board_camera = T_camera_board.inverse();
    cv::Mat image(h, w, CV_8UC1);
    for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
            double sum = 0.0;
            for (int k = 0; k < s * s; ++k) {
                const cv::Point2f& n = ideal[static_cast<std::size_t>((v * s + k / s) * w * s + u * s + k % s)];
                const Eigen::Vector3d o = T_board_camera.translation();
                const Eigen::Vector3d d = T_board_camera.linear() * Eigen::Vector3d(n.x, n.y, 1.0);
                const double t = -o.z() / d.z();
                sum += t > 0 ? shade(o.x() + t * d.x(), o.y() + t * d.y()) : 128.0;
            }
            image.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(std::lround(sum / (s * s)));
        }
    }
    return image;
}

/// A board of 9 x 6 inner corners, 30 mm squares, a white rim of one square, grey beyond.
double chessboard(double x, double y) {
    const double q = 0.03;
    if (x < -2 * q || y < -2 * q || x > 10 * q || y > 7 * q) return 128.0;
    if (x < -q || y < -q || x > 9 * q || y > 6 * q) return 255.0;
    return (static_cast<int>(std::floor(x / q)) + static_cast<int>(std::floor(y / q))) % 2 ? 20.0 : 235.0;
}

Eigen::Isometry3d board_pose(double roll_deg, double pitch_deg, double x, double y, double z) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(roll_deg * M_PI / 180, Eigen::Vector3d::UnitX()) *
                  Eigen::AngleAxisd(pitch_deg * M_PI / 180, Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(x, y, z);
    return T;
}

TEST(CameraDevices, AChessboardCalibrationFindsTheLensAndItsFileReadsBack) {
    const std::filesystem::path dir = testing::temp_dir("chessboard");
    std::vector<std::filesystem::path> images;
    const std::vector<Eigen::Isometry3d> poses = {
        board_pose(0, 0, -0.14, -0.08, 0.55),   board_pose(25, 0, -0.2, -0.05, 0.6),  board_pose(-25, 10, -0.1, -0.1, 0.6),
        board_pose(10, 30, -0.16, -0.1, 0.55),  board_pose(-15, -30, -0.05, -0.05, 0.6), board_pose(20, 20, -0.25, -0.12, 0.7),
        board_pose(-20, -15, -0.02, -0.02, 0.5), board_pose(5, -25, -0.3, -0.15, 0.75)};
    for (std::size_t k = 0; k < poses.size(); ++k) {
        images.push_back(dir / ("board" + std::to_string(k) + ".png"));
        cv::imwrite(images.back().string(), render(poses[k], kDistortion, chessboard));
    }
    images.push_back(dir / "blank.png");
    cv::imwrite(images.back().string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
    const ChessboardCalibration c = calibrate_chessboard(images, 9, 6, 0.03);
    EXPECT_EQ(c.images_used, 8);
    ASSERT_EQ(c.refused.size(), 1u);
    EXPECT_EQ(c.refused[0], "blank.png");
    const PinholeCamera& p = c.intrinsics.pinhole;
    std::printf("chessboard: fx %.1f fy %.1f cx %.1f cy %.1f k1 %.3f k2 %.3f, rms %.3f px\n", p.fx_px, p.fy_px, p.cx_px,
                p.cy_px, c.intrinsics.distortion[0], c.intrinsics.distortion[1], c.rms_px);
    EXPECT_NEAR(p.fx_px, 520.0, 5.0);
    EXPECT_NEAR(p.fy_px, 515.0, 5.0);
    EXPECT_NEAR(p.cx_px, 322.0, 4.0);
    EXPECT_NEAR(p.cy_px, 238.0, 4.0);
    EXPECT_NEAR(c.intrinsics.distortion[0], -0.12, 0.03);
    EXPECT_LT(c.rms_px, 0.3);

    write_camera_intrinsics(dir / "intrinsics.yaml", c.intrinsics, c.rms_px);
    const CameraIntrinsics back = read_camera_intrinsics(dir / "intrinsics.yaml");
    EXPECT_DOUBLE_EQ(back.pinhole.fx_px, p.fx_px);
    EXPECT_EQ(back.distortion, c.intrinsics.distortion);
    EXPECT_EQ(back.pinhole.width_px, 640);
    // Too few boards, a bad board, a broken file: refused by name.
    EXPECT_THROW(calibrate_chessboard({images[0], images.back()}, 9, 6, 0.03), std::invalid_argument);
    EXPECT_THROW(calibrate_chessboard(images, 6, 6, 0.03), std::invalid_argument);
    std::ofstream(dir / "broken.yaml") << "%YAML:1.0\nimage_width: 640\n";
    try {
        read_camera_intrinsics(dir / "broken.yaml");
        ADD_FAILURE() << "a file without its camera matrix was read";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("broken.yaml"), std::string::npos) << e.what();
    }
}

TEST(CameraDevices, AVideoCameraRemovesTheLensDistortion) {
    const std::filesystem::path dir = testing::temp_dir("video-camera");
    // Stripes on a wall 1 m ahead, seen through the distorting lens; the camera's image should be
    // the pinhole's view of the same wall.
    const auto stripes = [](double x, double y) { return std::fmod(std::floor(x / 0.05) + std::floor(y / 0.07), 2.0) != 0 ? 40.0 : 220.0; };
    const Eigen::Isometry3d wall = board_pose(0, 0, 0, 0, 1.0);
    for (int k = 0; k < 2; ++k) cv::imwrite((dir / ("frame" + std::to_string(k) + ".png")).string(), render(wall, kDistortion, stripes));
    const cv::Mat pinhole = render(wall, {}, stripes);
    CameraIntrinsics in;
    in.pinhole.fx_px = 520, in.pinhole.fy_px = 515, in.pinhole.cx_px = 322, in.pinhole.cy_px = 238;
    in.distortion = kDistortion;
    VideoCamera camera((dir / "frame%d.png").string(), in);
    const RgbImage image = camera.capture();
    ASSERT_FALSE(image.empty()) << camera.last_error();
    ASSERT_EQ(image.width, 640);
    // Away from the border (where undistortion pulls in pixels from outside), the same picture.
    int same = 0, total = 0;
    for (int v = 40; v < 440; ++v) {
        for (int u = 40; u < 600; ++u) {
            ++total;
            same += std::abs(static_cast<int>(image.pixel(u, v)[0]) - pinhole.at<std::uint8_t>(v, u)) < 40;
        }
    }
    EXPECT_GT(same, 0.97 * total) << same << " of " << total;
    EXPECT_FALSE(camera.capture().empty());
    EXPECT_TRUE(camera.capture().empty());  // the sequence ended
    EXPECT_NE(camera.last_error().find("no image"), std::string::npos);
    EXPECT_THROW(VideoCamera("/dev/video-nbv-none", in), std::runtime_error);
    // Images of another size than the intrinsics': none, and the reason.
    cv::imwrite((dir / "small0.png").string(), cv::Mat(120, 160, CV_8UC1, cv::Scalar(90)));
    VideoCamera small((dir / "small%d.png").string(), in);
    EXPECT_TRUE(small.capture().empty());
    EXPECT_NE(small.last_error().find("160 x 120, the intrinsics are for 640 x 480"), std::string::npos) << small.last_error();
}

}  // namespace
}  // namespace nbv::drivers
