#include <gtest/gtest.h>

#include "building_plan.hpp"
#include "nbv/drivers/sim/obstacle_map.hpp"
#include "nbv/drivers/sim/ray_caster.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/drivers/world/world_obj_writer.hpp"
#include "nbv/engine/robot_description.hpp"
#include "test_worlds.hpp"

namespace nbv::assets {
namespace {

TEST(BuiltinBuilding, GeneratorWritesExactlyTheCommittedFiles) {
    const auto dir = testing::temp_dir("building");
    drivers::write_world_obj(dir, "building", make_builtin_building(builtin_building_plan()));
    const auto committed = testing::builtin_world().parent_path();
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        ++files;
        const auto name = entry.path().filename();
        EXPECT_EQ(testing::read_file(entry.path()), testing::read_file(committed / name))
            << name << " differs: run `cmake --build build --target regenerate_building`";
    }
    EXPECT_GE(files, 8);
}

TEST(BuiltinBuilding, ThreeRoomsUnderTheRangeAndALongCorridor) {
    const BuildingPlan plan = builtin_building_plan();
    int rooms = 0, corridors = 0;
    for (const Space& s : plan.spaces) {
        const Eigen::Vector2d size = s.floor.sizes();
        if (s.is_room) {
            ++rooms;
            EXPECT_LT(size.maxCoeff(), 8.0) << s.name;
        } else {
            ++corridors;
            EXPECT_GT(size.maxCoeff(), 8.0) << s.name;
        }
    }
    EXPECT_EQ(rooms, 3);
    EXPECT_EQ(corridors, 1);
    EXPECT_NEAR(plan.ceiling_m, 2.6, 1e-9);
}

TEST(BuiltinBuilding, DoorsArePassableWithWallAboveThem) {
    const BuildingPlan plan = builtin_building_plan();
    const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
    const nbv::RobotDescription robot;
    const drivers::ObstacleMap map(world, robot.height_m);
    const drivers::RayCaster caster(world);
    ASSERT_EQ(plan.doors.size(), 3u);
    for (const Door& door : plan.doors) {
        EXPECT_NEAR(door.width_m, 0.9, 1e-9);
        EXPECT_NEAR(door.height_m, 2.0, 1e-9);
        // The robot fits through the middle of the door ...
        EXPECT_GE(map.clearance_m(door.centre), robot.footprint_radius_m) << door.between;
        // ... but not beside it: the door is 0.9 m wide.
        const Eigen::Vector2d beside = door.centre + Eigen::Vector2d(0.5, 0.0);
        EXPECT_LT(map.clearance_m(beside), robot.footprint_radius_m) << door.between;
        // Above the opening there is wall from 2.0 m up.
        const auto up = caster.cast({float(door.centre.x()), float(door.centre.y()), 1.0f},
                                    Eigen::Vector3f::UnitZ(), 5.0f);
        ASSERT_TRUE(up.has_value());
        EXPECT_NEAR(up->distance_m, 1.0f, 1e-3f) << door.between;
    }
    // Inside the rooms the ceiling is at 2.6 m.
    const auto up = caster.cast({3.0f, 6.0f, 1.0f}, Eigen::Vector3f::UnitZ(), 5.0f);
    ASSERT_TRUE(up.has_value());
    EXPECT_NEAR(up->distance_m, 1.6f, 1e-3f);
}

}  // namespace
}  // namespace nbv::assets
