// A raw camera's pictures undistorted by its CameraInfo (drivers/ros/src/camera_undistortion.hpp):
// dots drawn where a plumb_bob lens puts a grid of points land back on the grid's ideal pinhole
// pixels; a model it does not read is refused by name.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "camera_undistortion.hpp"

namespace nbv {
namespace {

sensor_msgs::CameraInfo lens(const std::string& model, std::vector<double> D) {
    sensor_msgs::CameraInfo m;
    m.width = 640, m.height = 480;
    m.K = {500.0, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0};
    m.distortion_model = model;
    m.D = std::move(D);
    return m;
}

TEST(CameraUndistortion, ADistortedGridLandsOnItsPinholePixels) {
    const sensor_msgs::CameraInfo m = lens("plumb_bob", {-0.28, 0.09, 0.001, -0.0015, 0.0});
    std::vector<cv::Point3d> rays;
    std::vector<cv::Point2d> ideal;
    for (int v = 60; v <= 420; v += 60) {
        for (int u = 80; u <= 560; u += 80) {
            ideal.emplace_back(u, v);
            rays.emplace_back((u - 320.0) / 500.0, (v - 240.0) / 500.0, 1.0);
        }
    }
    std::vector<cv::Point2d> distorted;
    const cv::Matx33d K(500, 0, 320, 0, 500, 240, 0, 0, 1);
    cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::Mat(m.D, true), distorted);
    cv::Mat raw(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
    for (const cv::Point2d& p : distorted) cv::circle(raw, cv::Point(cvRound(p.x * 16), cvRound(p.y * 16)), 3 * 16, cv::Scalar(255, 255, 255), -1, cv::LINE_AA, 4);
    RgbImage picture;
    picture.width = 640, picture.height = 480;
    picture.rgb.assign(raw.data, raw.data + raw.total() * 3);

    std::string why;
    const std::optional<drivers::Undistortion> u = drivers::Undistortion::of(m, why);
    ASSERT_TRUE(u) << why;
    const RgbImage out = u->apply(picture);
    ASSERT_EQ(out.width, 640);
    double worst_px = 0.0, moved_px = 0.0;
    for (std::size_t k = 0; k < ideal.size(); ++k) {
        // The bright pixels' centroid about the ideal pixel.
        double sum = 0, x = 0, y = 0;
        for (int dy = -9; dy <= 9; ++dy) {
            for (int dx = -9; dx <= 9; ++dx) {
                const int px = static_cast<int>(ideal[k].x) + dx, py = static_cast<int>(ideal[k].y) + dy;
                const double w = out.pixel(px, py)[0];
                sum += w, x += w * px, y += w * py;
            }
        }
        ASSERT_GT(sum, 0) << k;
        worst_px = std::max(worst_px, std::hypot(x / sum - ideal[k].x, y / sum - ideal[k].y));
        moved_px = std::max(moved_px, std::hypot(distorted[k].x - ideal[k].x, distorted[k].y - ideal[k].y));
    }
    std::printf("undistorted: dots the lens moved up to %.1f px lie within %.2f px of their pinhole pixels\n", moved_px, worst_px);
    EXPECT_GT(moved_px, 20.0);
    EXPECT_LT(worst_px, 0.5);
    EXPECT_TRUE(u->apply(RgbImage{}).empty());  // not the CameraInfo's size
}

TEST(CameraUndistortion, AModelItDoesNotReadIsRefusedByName) {
    std::string why;
    EXPECT_FALSE(drivers::Undistortion::of(lens("kannala_brandt_8", {0.1}), why));
    EXPECT_NE(why.find("the distortion model 'kannala_brandt_8' is not read"), std::string::npos) << why;
    EXPECT_FALSE(drivers::Undistortion::of(lens("plumb_bob", {0.1, 0.2}), why));
    EXPECT_NE(why.find("has 2 values, not 5 or 8"), std::string::npos) << why;
    EXPECT_TRUE(drivers::Undistortion::of(lens("equidistant", {0.01, 0.0, 0.0, 0.0}), why)) << why;
}

}  // namespace
}  // namespace nbv
