// A cloud about one origin as the engine's depth image (cloud_image.hpp): a RoSi image's own
// points come back cell for cell, whatever order they come in; the nearer of two points in a
// cell stays; points behind the scanner, beyond the range or not finite are left out and counted.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "nbv/engine/acquisition/cloud_image.hpp"

namespace nbv {
namespace {

/// A RoSi image of a box room 3 x 4 x 2.5 m about the origin, its points and remission.
DepthImage box_image(const RosiGeometry& g) {
    DepthImage image = DepthImage::empty(g);
    for (int i = 0; i < image.size(); ++i) {
        const Eigen::Vector3d d = rosi_direction(image.alpha_rad[i], image.beta_rad[i]);
        double t = 1e9;
        const Eigen::Vector3d half(1.25, 1.5, 2.0);  // x up, y right, z forward
        for (int a = 0; a < 3; ++a) {
            if (std::abs(d[a]) > 1e-9) t = std::min(t, half[a] / std::abs(d[a]));
        }
        image.range_m[i] = static_cast<float>(t);
        image.remission[i] = static_cast<float>(0.2 + 0.6 * std::abs(d.x()));
        image.status[i] = t <= g.max_range_m ? PointStatus::Valid : PointStatus::NoReturn;
    }
    return image;
}

TEST(CloudImage, ARosiImagesOwnPointsComeBackCellForCell) {
    const RosiGeometry g;
    const DepthImage original = box_image(g);
    std::vector<std::pair<Eigen::Vector3f, float>> cloud;
    for (int i = 0; i < original.size(); ++i) {
        if (original.valid(i)) cloud.push_back({original.point(i), original.remission[i]});
    }
    std::shuffle(cloud.begin(), cloud.end(), std::mt19937(7));
    std::vector<Eigen::Vector3f> points;
    std::vector<float> remission;
    for (const auto& [p, r] : cloud) points.push_back(p), remission.push_back(r);
    CloudImageReport report;
    const DepthImage image = cloud_image(points, remission, g, &report);
    ASSERT_EQ(image.rows, original.rows);
    ASSERT_EQ(image.cols, original.cols);
    int same = 0;
    double worst_m = 0.0;
    for (int i = 0; i < image.size(); ++i) {
        if (!original.valid(i)) continue;
        same += image.valid(i) && std::abs(image.range_m[i] - original.range_m[i]) < 1e-4 &&
                std::abs(image.remission[i] - original.remission[i]) < 1e-6;
        if (image.valid(i)) worst_m = std::max(worst_m, static_cast<double>((image.point(i) - original.point(i)).norm()));
    }
    EXPECT_EQ(same, original.count(PointStatus::Valid));
    EXPECT_LT(worst_m, 1e-5);
    EXPECT_EQ(report.cells, original.count(PointStatus::Valid));
    EXPECT_EQ(report.behind, 0);
}

TEST(CloudImage, TheNearerPointOfACellStaysAndTheRestIsCounted) {
    const RosiGeometry g;
    const Eigen::Vector3f ahead(0.0f, 0.0f, 3.0f);
    const std::vector<Eigen::Vector3f> points = {ahead, 0.5f * ahead, Eigen::Vector3f(0.0f, 0.0f, -2.0f),
                                                 Eigen::Vector3f(0.0f, 0.0f, 20.0f), Eigen::Vector3f(NAN, 0.0f, 1.0f)};
    CloudImageReport report;
    const DepthImage image = cloud_image(points, {}, g, &report);
    EXPECT_EQ(image.count(PointStatus::Valid), 1);
    EXPECT_EQ(report.behind, 1);
    EXPECT_EQ(report.out_of_range, 2);
    for (int i = 0; i < image.size(); ++i) {
        if (image.valid(i)) {
            EXPECT_FLOAT_EQ(image.range_m[i], 1.5f);
        }
    }
    EXPECT_THROW(cloud_image(points, {0.5f}, g), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
