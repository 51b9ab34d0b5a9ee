#include <gtest/gtest.h>

#include <algorithm>

#include "nbv/engine/math/random.hpp"
#include "nbv/engine/registration/surfel_cloud.hpp"
#include "nbv/engine/registration/voxel_hash.hpp"

namespace nbv {
namespace {

std::vector<Eigen::Vector3f> random_points(int n, std::uint64_t seed, float extent) {
    Rng rng(seed);
    std::vector<Eigen::Vector3f> points;
    for (int i = 0; i < n; ++i) {
        points.emplace_back(rng.uniform(-extent, extent), rng.uniform(-extent, extent),
                            rng.uniform(-extent, extent));
    }
    return points;
}

TEST(VoxelHash, FindsEveryPointWithinOneCellLikeBruteForce) {
    for (int n : {0, 1, 7, 2000}) {
        const auto points = random_points(n, 1 + n, 3.0f);
        const VoxelHash hash(points, 0.5);
        for (const auto& q : random_points(200, 99, 3.5f)) {
            std::vector<std::uint32_t> found;
            hash.for_each_near(q, [&](std::uint32_t i) {
                if ((points[i] - q).norm() <= 0.5f) found.push_back(i);
            });
            std::vector<std::uint32_t> expected;
            for (std::uint32_t i = 0; i < points.size(); ++i) {
                if ((points[i] - q).norm() <= 0.5f) expected.push_back(i);
            }
            std::sort(found.begin(), found.end());
            ASSERT_EQ(found, expected) << "n = " << n;
        }
    }
}

TEST(VoxelDownsample, AveragesPerCellAndKeepsTheTotalWeight) {
    SurfelCloud cloud;
    const Eigen::Vector3f n(0, 0, 1);
    cloud.push_back({0.1f, 0.1f, 0.1f}, n, 0.2f, Eigen::Vector3f::Zero(), 1.0f);
    cloud.push_back({0.3f, 0.3f, 0.3f}, n, 0.4f, Eigen::Vector3f::Ones(), 1.0f);
    cloud.push_back({1.5f, 0.1f, 0.1f}, -n, 0.9f, Eigen::Vector3f::Ones(), 2.0f);
    const SurfelCloud out = voxel_downsample(cloud, 1.0);
    ASSERT_EQ(out.size(), 2u);
    float total = 0;
    for (float w : out.weight) total += w;
    EXPECT_FLOAT_EQ(total, 4.0f);
    const int first = out.points[0].x() < 1.0f ? 0 : 1;
    EXPECT_TRUE(out.points[first].isApprox(Eigen::Vector3f(0.2f, 0.2f, 0.2f)));
    EXPECT_FLOAT_EQ(out.remission[first], 0.3f);
    EXPECT_TRUE(out.normals[1 - first].isApprox(-n));
}

TEST(VoxelDownsample, UnknownNormalsAddNothingAndAVoxelOfOnlyThoseIsLeftOut) {
    SurfelCloud cloud;
    const Eigen::Vector3f n(0, 0, 1);
    cloud.push_back({0.1f, 0.1f, 0.1f}, Eigen::Vector3f::Zero(), 0.2f, Eigen::Vector3f::Zero(), 1.0f);
    cloud.push_back({0.3f, 0.3f, 0.3f}, -n, 0.4f, Eigen::Vector3f::Ones(), 1.0f);
    cloud.push_back({0.5f, 0.5f, 0.5f}, -n, 0.6f, Eigen::Vector3f::Ones(), 1.0f);
    cloud.push_back({1.5f, 0.1f, 0.1f}, Eigen::Vector3f::Zero(), 0.9f, Eigen::Vector3f::Ones(), 1.0f);
    const SurfelCloud out = voxel_downsample(cloud, 1.0);
    ASSERT_EQ(out.size(), 1u) << "the voxel of one point without a normal is left out";
    EXPECT_TRUE(out.normals[0].isApprox(-n)) << "the known normals alone, not flipped by the unknown first";
    EXPECT_TRUE(out.points[0].isApprox(Eigen::Vector3f(0.3f, 0.3f, 0.3f))) << "its point still counts";
    EXPECT_FLOAT_EQ(out.weight[0], 3.0f);
}

}  // namespace
}  // namespace nbv
