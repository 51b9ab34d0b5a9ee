#include <gtest/gtest.h>

#include <cmath>

#include "nbv/engine/acquisition/invalid_points.hpp"
#include "synthetic_scans.hpp"

namespace nbv {
namespace {

using testing::plane_range;
using testing::synthetic_image;

// A wall 3 m in front of the scanner (scanner z), nothing else.
std::optional<double> wall(const Eigen::Vector3d& dir) {
    return plane_range(dir, Eigen::Vector3d::UnitZ(), 3.0);
}

RobotDescription robot_without_body() {
    RobotDescription robot;
    robot.body_robot.clear();
    return robot;
}

TEST(InvalidPoints, OutOfRangeTooCloseAndNotFinite) {
    DepthImage image = synthetic_image(wall);
    const int far = image.index(90, 180), near = image.index(90, 181), nan = image.index(90, 182);
    image.range_m[far] = 8.5f;
    image.range_m[near] = 0.05f;
    image.range_m[nan] = std::nanf("");
    const auto counts = mark_invalid_points(image, robot_without_body());
    EXPECT_EQ(image.status[far], PointStatus::OutOfRange);
    EXPECT_EQ(image.status[near], PointStatus::OutOfRange);
    EXPECT_EQ(image.status[nan], PointStatus::OutOfRange);
    EXPECT_GE(counts.out_of_range, 3);
    EXPECT_EQ(counts.robot_body, 0);
}

TEST(InvalidPoints, NoReturnCellsStayNoReturn) {
    DepthImage image = synthetic_image([](const Eigen::Vector3d&) { return std::nullopt; });
    mark_invalid_points(image, robot_without_body());
    EXPECT_EQ(image.count(PointStatus::NoReturn), image.size());
}

TEST(InvalidPoints, PointsOnTheRobotAreFoundThroughTheMount) {
    const RobotDescription robot;
    const Eigen::Isometry3d T_scanner_robot = robot.T_robot_scanner.inverse();
    // Aim one beam just under the top of the base, in front of the mast; another over the floor
    // 2 m ahead at that height.
    const double top_m = robot.body_robot.front().max.z() - 0.01;
    const Eigen::Vector3d on_body = T_scanner_robot * Eigen::Vector3d(0.1, 0.0, top_m);
    const Eigen::Vector3d off_body = T_scanner_robot * Eigen::Vector3d(2.0, 0.0, top_m);
    DepthImage image = synthetic_image([](const Eigen::Vector3d&) { return std::nullopt; });
    auto nearest_cell = [&](const Eigen::Vector3d& p) {
        int best = 0;
        double best_dot = -2;
        for (int i = 0; i < image.size(); ++i) {
            const double d = rosi_direction(image.alpha_rad[i], image.beta_rad[i]).dot(p.normalized());
            if (d > best_dot) best_dot = d, best = i;
        }
        return best;
    };
    const int a = nearest_cell(on_body), b = nearest_cell(off_body);
    image.range_m[a] = static_cast<float>(on_body.norm());
    image.range_m[b] = static_cast<float>(off_body.norm());
    image.status[a] = image.status[b] = PointStatus::Valid;
    const auto counts = mark_invalid_points(image, robot);
    EXPECT_EQ(image.status[a], PointStatus::RobotBody);
    EXPECT_EQ(image.status[b], PointStatus::Valid);
    EXPECT_EQ(counts.robot_body, 1);
}

TEST(InvalidPoints, MixedReturnsInADepthGapAreFoundSurfacesKept) {
    // Foreground wall at 2 m for y < 0, background at 2.5 m: at the step, put one return halfway
    // into the gap on every scan line that crosses it.
    DepthImage image = synthetic_image(testing::step_scene, 0.01, 3);
    std::vector<int> planted;
    for (int r = 0; r < image.rows; ++r) {
        for (int c = 1; c + 1 < image.cols; ++c) {
            const int i = image.index(r, c), j = image.index(r, c + 1);
            if (!image.valid(i) || !image.valid(j)) continue;
            if (std::abs(image.range_m[i] - image.range_m[j]) > 0.3f) {
                const float near = std::min(image.range_m[i], image.range_m[j]);
                const float far = std::max(image.range_m[i], image.range_m[j]);
                image.range_m[i] = near + 0.5f * (far - near);
                planted.push_back(i);
                break;
            }
        }
    }
    ASSERT_GT(planted.size(), 100u);
    const int surface_points = image.count(PointStatus::Valid) - static_cast<int>(planted.size());
    const auto counts = mark_invalid_points(image, robot_without_body());
    int found = 0;
    for (int i : planted) found += image.status[i] == PointStatus::MixedReturn;
    EXPECT_GE(found, static_cast<int>(0.95 * planted.size()));
    // Real surface points are kept: at most 1% of them are wrongly dropped.
    EXPECT_LE(counts.mixed_return - found, surface_points / 100);
}

TEST(InvalidPoints, AGrazingFloorIsNotMistakenForMixedReturns) {
    // The floor 0.85 m below the scanner (scanner x is up), seen out to the 8 m range.
    DepthImage image = synthetic_image(
        [](const Eigen::Vector3d& dir) -> std::optional<double> {
            auto d = plane_range(dir, -Eigen::Vector3d::UnitX(), 0.85);
            if (!d || *d > 7.9) return std::nullopt;
            return d;
        },
        0.01, 4);
    const int valid = image.count(PointStatus::Valid);
    const auto counts = mark_invalid_points(image, robot_without_body());
    EXPECT_LE(counts.mixed_return, valid / 200);
}

}  // namespace
}  // namespace nbv
