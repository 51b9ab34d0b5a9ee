#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "nbv/engine/acquisition/mean_filter.hpp"
#include "synthetic_scans.hpp"

namespace nbv {
namespace {

// RMS distance of the valid points to the plane z = offset_of(point).
double plane_rms(const PointGrid& grid, const std::function<double(const Eigen::Vector3f&)>& z) {
    double sum = 0;
    int n = 0;
    for (int i = 0; i < grid.size(); ++i) {
        if (!grid.valid[i]) continue;
        const double e = grid.xyz[i].z() - z(grid.xyz[i]);
        sum += e * e, ++n;
    }
    return std::sqrt(sum / n);
}

std::optional<double> wall(const Eigen::Vector3d& dir) {
    if (dir.z() < 0.5) return std::nullopt;  // a 3 m wall filling the central part of the view
    return 3.0 / dir.z();
}

TEST(MeanFilter, LowersPlaneNoiseAtLeastTwofold) {
    const PointGrid raw = PointGrid::from_image(testing::synthetic_image(wall, 0.01, 11));
    const PointGrid smooth = mean_filter(raw, {});
    auto z = [](const Eigen::Vector3f&) { return 3.0; };
    const double before = plane_rms(raw, z), after = plane_rms(smooth, z);
    std::printf("plane noise: %.2f mm before, %.2f mm after the filter\n", before * 1e3, after * 1e3);
    EXPECT_NEAR(before, 0.01, 0.002);
    EXPECT_LT(after, before / 2.0) << "before " << before << " after " << after;
}

// Points more than 3 sigma (3 cm) off both walls of the step scene: "in the gap".
int points_in_gap(const PointGrid& grid) {
    int n = 0;
    for (int i = 0; i < grid.size(); ++i) {
        if (!grid.valid[i]) continue;
        const float z = grid.xyz[i].z();
        n += std::abs(z - 2.0f) > 0.03f && std::abs(z - 2.5f) > 0.03f;
    }
    return n;
}

TEST(MeanFilter, KeepsADepthStepAStep) {
    const PointGrid raw = PointGrid::from_image(testing::synthetic_image(testing::step_scene, 0.01, 12));
    const PointGrid smooth = mean_filter(raw, {3, 3, 0.04});
    // The noise alone puts a few raw points beyond 3 sigma; filtering must not add any.
    EXPECT_LE(points_in_gap(smooth), points_in_gap(raw));
    // Without the delta rule the same box filter smears the step: the test can tell.
    const PointGrid smeared = mean_filter(raw, {3, 3, 10.0});
    EXPECT_GT(points_in_gap(smeared), 3 * points_in_gap(raw) + 100);
    // And each side is smoother than before.
    auto z_of = [](const Eigen::Vector3f& p) { return p.y() < 0 ? 2.0 : 2.5; };
    EXPECT_LT(plane_rms(smooth, z_of), plane_rms(raw, z_of) / 2.0);
}

TEST(MeanFilter, InvalidCellsNeitherChangeNorContribute) {
    DepthImage image = testing::synthetic_image(wall, 0.0, 13);
    const int far = image.index(90, 180);
    image.range_m[far] = 100.0f;  // a wild value in a cell marked invalid
    image.status[far] = PointStatus::OutOfRange;
    const PointGrid raw = PointGrid::from_image(image);
    const PointGrid smooth = mean_filter(raw, {5, 4, 0.04});
    EXPECT_FALSE(smooth.valid[far]);
    // Without noise on a plane, averaging stays on the plane: the wild value did not leak in.
    for (int i = 0; i < smooth.size(); ++i) {
        if (smooth.valid[i]) {
            ASSERT_NEAR(smooth.xyz[i].z(), 3.0f, 1e-4f);
        }
    }
}

TEST(MeanFilter, ZeroIterationsIsTheIdentity) {
    const PointGrid raw = PointGrid::from_image(testing::synthetic_image(wall, 0.01, 14));
    const PointGrid same = mean_filter(raw, {3, 0, 0.04});
    for (int i = 0; i < raw.size(); ++i) ASSERT_EQ(raw.xyz[i], same.xyz[i]);
}

TEST(MeanFilter, RejectsBadParameters) {
    const PointGrid raw = PointGrid::from_image(testing::synthetic_image(wall));
    EXPECT_THROW(mean_filter(raw, {4, 1, 0.04}), std::invalid_argument);
    EXPECT_THROW(mean_filter(raw, {0, 1, 0.04}), std::invalid_argument);
    EXPECT_THROW(mean_filter(raw, {3, -1, 0.04}), std::invalid_argument);
    EXPECT_THROW(mean_filter(raw, {3, 1, -0.1}), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
