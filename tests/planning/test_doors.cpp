// Doors on the grid: a lintel between walls within the width bound is a door; an opening
// without a lintel or a wide one is not; the door set keeps doors once, with their used flag.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "nbv/engine/planning/doors.hpp"
#include "synthetic_grids.hpp"

namespace nbv {
namespace {

using testing::rooms_with_opening;

TEST(Doors, ALintelBetweenWallsIsADoor) {
    const std::vector<Door> doors = find_doors(rooms_with_opening(0.9f, true));
    ASSERT_EQ(doors.size(), 1u);
    EXPECT_NEAR(doors[0].center.x(), 4.0, 0.06);
    EXPECT_NEAR(doors[0].center.y(), 2.0, 0.06);
    EXPECT_NEAR(doors[0].width_m, 0.9, 0.1);
    EXPECT_NEAR(std::cos(doors[0].crossing_yaw_rad), 1.0, 1e-9);  // crossed along x
    EXPECT_FALSE(doors[0].used);
}

TEST(Doors, ADoorInAWallAtAnyAngle) {
    // The two rooms turned about the door's centre: the door is found with its width, and is
    // crossed across the turned wall.
    for (const double turn_deg : {20.0, 30.0, 45.0, 70.0}) {
        const Eigen::Vector3f centre(4.0f, 2.0f, 0.0f);
        const Eigen::Matrix3f R = Eigen::AngleAxisf(static_cast<float>(turn_deg * M_PI / 180.0), Eigen::Vector3f::UnitZ()).matrix();
        std::vector<Eigen::Vector3f> points = testing::rooms_with_opening_points(0.9f, true);
        for (Eigen::Vector3f& p : points) p = centre + R * (p - centre);
        const std::vector<Door> doors = find_doors(testing::grid_of(points));
        ASSERT_EQ(doors.size(), 1u) << turn_deg << " deg";
        EXPECT_LT((doors[0].center - Eigen::Vector2d(4.0, 2.0)).norm(), 0.1) << turn_deg << " deg";
        EXPECT_NEAR(doors[0].width_m, 0.9, 0.1) << turn_deg << " deg";
        // Along the turned x axis, either way, within half the 15 deg step.
        EXPECT_GT(std::abs(std::cos(doors[0].crossing_yaw_rad - turn_deg * M_PI / 180.0)), std::cos(M_PI / 24) - 1e-9)
            << turn_deg << " deg: crossed at " << doors[0].crossing_yaw_rad * 180.0 / M_PI;
    }
}

TEST(Doors, NoLintelOrTooWideIsNoDoor) {
    EXPECT_TRUE(find_doors(rooms_with_opening(0.9f, false)).empty());
    EXPECT_TRUE(find_doors(rooms_with_opening(2.0f, true)).empty());
    EXPECT_THROW(find_doors(rooms_with_opening(0.9f, true), DoorParams{1.0, 0.5, 3}), std::invalid_argument);
}

TEST(Doors, TheSetKeepsEachDoorOnceWithItsFlag) {
    const std::vector<Door> found = find_doors(rooms_with_opening(0.9f, true));
    DoorSet set;
    EXPECT_EQ(set.merge(found), 1);
    set.mark_used(0);
    Door again = found[0];
    again.center.y() += 0.3;  // seen again, a little elsewhere: the same door
    again.width_m = 0.85;
    EXPECT_EQ(set.merge({again}), 0);
    EXPECT_TRUE(set.doors()[0].used);
    // The later detection's geometry (the grid has grown since the first).
    EXPECT_NEAR(set.doors()[0].center.y(), again.center.y(), 1e-12);
    EXPECT_DOUBLE_EQ(set.doors()[0].width_m, 0.85);
    EXPECT_EQ(set.nearest_unused({0.0, 0.0}), -1);
    Door other = found[0];
    other.center = {10.0, 2.0};
    EXPECT_EQ(set.merge({other}), 1);
    EXPECT_EQ(set.nearest_unused({0.0, 0.0}), 1);
}

}  // namespace
}  // namespace nbv

#include "building_grid.hpp"

namespace nbv {
namespace {

TEST(Doors, ARefusedDoorStaysRefusedAndIsNotTheNearestUnused) {
    const std::vector<Door> found = find_doors(rooms_with_opening(0.9f, true));
    DoorSet set;
    set.merge(found);
    ASSERT_EQ(set.nearest_unused(found[0].center), 0);
    set.mark_refused(0);
    EXPECT_EQ(set.nearest_unused(found[0].center), -1);
    set.merge(found);  // seen again: still refused
    EXPECT_TRUE(set.doors()[0].refused);
    EXPECT_FALSE(set.doors()[0].used);
}

TEST(Doors, TheBuiltInBuildingsThreeDoorsFromSimulatedImages) {
    // Images in the corridor and the three rooms at their true poses; the doors' centres are the
    // generator's (assets/generator/building_plan.cpp).
    const AttributedGrid grid = testing::builtin_building_grid();
    const std::vector<Door> doors = find_doors(grid);
    ASSERT_EQ(doors.size(), 3u);
    for (const Eigen::Vector2d& truth : {Eigen::Vector2d(2.95, 2.05), Eigen::Vector2d(9.45, 2.05),
                                        Eigen::Vector2d(6.95, -0.05)}) {
        const auto nearest = std::min_element(doors.begin(), doors.end(), [&](const Door& a, const Door& b) {
            return (a.center - truth).norm() < (b.center - truth).norm();
        });
        // Within 0.2 m: the centre is the mean of the lintel cells seen, and room C's door is
        // seen 15 cm off along its wall from these six places (part of its lintel is unseen).
        EXPECT_LT((nearest->center - truth).norm(), 0.2) << truth.transpose() << " found " << nearest->center.transpose();
        EXPECT_NEAR(nearest->width_m, 0.9, 0.15);
        EXPECT_LT(std::abs(std::sin(nearest->crossing_yaw_rad - M_PI / 2)), 1e-9);  // along y
    }
}

}  // namespace
}  // namespace nbv
