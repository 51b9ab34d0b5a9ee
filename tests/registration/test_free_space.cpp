// The free-space check of a registration: points of a new image that lie where a reference
// image saw through (in front of its return along the same direction) refute the pose.
#include <gtest/gtest.h>

#include <cmath>

#include "nbv/engine/registration/free_space.hpp"

namespace nbv {
namespace {

// The inside of a box room [-3, 3] x [-2, 2] x [-1, 1.6] seen from the origin: points every
// 2 cm on the walls, floor and ceiling, with their inward normals.
SurfelCloud box_from_inside() {
    SurfelCloud cloud;
    const auto face = [&](int axis, float at, float sign) {
        const float lo[3] = {-3, -2, -1}, hi[3] = {3, 2, 1.6f};
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (float a = lo[u]; a <= hi[u]; a += 0.02f) {
            for (float b = lo[v]; b <= hi[v]; b += 0.02f) {
                Eigen::Vector3f p, n = Eigen::Vector3f::Zero();
                p[axis] = at, p[u] = a, p[v] = b;
                n[axis] = sign;
                cloud.push_back(p, n, 0.5f, Eigen::Vector3f::Constant(0.5f), 1.0f);
            }
        }
    };
    face(0, -3, 1), face(0, 3, -1), face(1, -2, 1), face(1, 2, -1), face(2, -1, 1), face(2, 1.6f, -1);
    return cloud;
}

Eigen::Isometry3d shifted(double x, double y) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(x, y, 0);
    return T;
}

TEST(FreeSpace, TheRangeImageHoldsTheNearestReturnPerDirection) {
    const SurfelCloud box = box_from_inside();
    const SphericalRangeImage ranges(box.points, FreeSpaceCheckParams{}.bin_rad);
    EXPECT_NEAR(ranges.range_m({1, 0, 0}), 3.0, 0.01);
    EXPECT_NEAR(ranges.range_m({0, -5, 0}), 2.0, 0.01);
    EXPECT_NEAR(ranges.range_m({1, 0.5, 0.3}), std::sqrt(9 + 2.25 + 0.81), 0.02);
    const SphericalRangeImage front_only(std::vector<Eigen::Vector3f>{{3, 0, 0}}, FreeSpaceCheckParams{}.bin_rad);
    EXPECT_LT(front_only.range_m({-1, 0, 0}), 0.0f);  // nothing seen that way: unknown
    EXPECT_THROW(SphericalRangeImage(box.points, 0.0), std::invalid_argument);
}

TEST(FreeSpace, TheSameRoomAtItsPoseIsConsistentAndInsideTheRoomIsNot) {
    const SurfelCloud box = box_from_inside();
    const SphericalRangeImage ranges(box.points, FreeSpaceCheckParams{}.bin_rad);
    const std::vector<FreeSpaceReference> reference = {{&ranges, Eigen::Isometry3d::Identity()}};
    const FreeSpaceViolation same = free_space_violation(box, Eigen::Isometry3d::Identity(), reference);
    EXPECT_GT(same.checked, 1000);
    EXPECT_EQ(same.violating, 0);
    // The box moved by 0.3 m: its west wall stands inside the room the reference saw through
    // (and its east wall behind the reference's, in space it could not see).
    const FreeSpaceViolation moved = free_space_violation(box, shifted(0.3, 0.0), reference);
    EXPECT_GT(moved.share(), 0.05);
    // Within the margin (10 cm plus 2% of the range): no violation.
    EXPECT_EQ(free_space_violation(box, shifted(0.05, 0.0), reference).violating, 0);
}

TEST(FreeSpace, UnseenAndGrazingSurfacesAreNotJudged) {
    SurfelCloud wall;  // a wall at x = 2 seen edge-on from the reference: normal along y
    for (float x = 1.0f; x <= 2.0f; x += 0.02f) {
        wall.push_back({x, 0.5f, 0.0f}, {0, 1, 0}, 0.5f, Eigen::Vector3f::Constant(0.5f), 1.0f);
    }
    const SurfelCloud box = box_from_inside();
    const SphericalRangeImage ranges(box.points, FreeSpaceCheckParams{}.bin_rad);
    FreeSpaceCheckParams params;
    params.point_stride = 1;
    const FreeSpaceViolation v = free_space_violation(wall, Eigen::Isometry3d::Identity(), {{&ranges, Eigen::Isometry3d::Identity()}}, params);
    EXPECT_GT(v.checked, 0);  // seen 63..76 deg off its normal: the nearer part is judged, inside
    EXPECT_GT(v.violating, 0);
    // The same wall through the reference itself: every ray grazes it, nothing is judged.
    SurfelCloud grazing;
    for (float x = 1.0f; x <= 2.0f; x += 0.02f) {
        grazing.push_back({x, 0.0f, 0.0f}, {0, 1, 0}, 0.5f, Eigen::Vector3f::Constant(0.5f), 1.0f);
    }
    EXPECT_EQ(free_space_violation(grazing, Eigen::Isometry3d::Identity(), {{&ranges, Eigen::Isometry3d::Identity()}}, params).checked, 0);
    // Nothing known beyond: a reference that saw only one direction judges nothing else.
    const SphericalRangeImage front_only(std::vector<Eigen::Vector3f>{{3, 0, 0}}, params.bin_rad);
    EXPECT_EQ(free_space_violation(box, shifted(0.0, 0.0), {{&front_only, Eigen::Isometry3d::Identity()}}, params).violating, 0);
}

}  // namespace
}  // namespace nbv
