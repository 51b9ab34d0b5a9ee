// The random-building suite's generator: reproducible, every space reachable through doors, the
// ranges issue 22 asks for, and the hard cases present among the suite's 30 worlds.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "nbv/drivers/sim/obstacle_map.hpp"
#include "nbv/drivers/sim/ray_caster.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/drivers/world/world_obj_writer.hpp"
#include "random_building.hpp"
#include "test_worlds.hpp"

namespace nbv::assets {
namespace {

constexpr int kSuiteWorlds = 30;

std::vector<RandomLayout> suite_layouts() {
    std::vector<RandomLayout> out;
    for (int w = 1; w <= kSuiteWorlds; ++w) out.push_back(make_random_layout(w));
    return out;
}

TEST(RandomBuildings, TheSameSeedWritesTheSameBytesAndAnotherSeedOthers) {
    const auto a = testing::temp_dir("random_a"), b = testing::temp_dir("random_b"), c = testing::temp_dir("random_c");
    drivers::write_world_obj(a, "building", make_random_building(make_random_layout(7)));
    drivers::write_world_obj(b, "building", make_random_building(make_random_layout(7)));
    drivers::write_world_obj(c, "building", make_random_building(make_random_layout(8)));
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(a)) {
        ++files;
        EXPECT_EQ(testing::read_file(entry.path()), testing::read_file(b / entry.path().filename())) << entry.path();
    }
    EXPECT_GE(files, 3);
    EXPECT_NE(testing::read_file(a / "building.obj"), testing::read_file(c / "building.obj"));
}

TEST(RandomBuildings, SizesAreInTheIssuesRanges) {
    for (const RandomLayout& l : suite_layouts()) {
        SCOPED_TRACE("world " + std::to_string(l.seed));
        EXPECT_GE(l.ceiling_m, 2.3 - 1e-9);
        EXPECT_LE(l.ceiling_m, 3.5 + 1e-9);
        EXPECT_GE(l.floor_thickness_m, 0.0);
        EXPECT_LE(l.floor_thickness_m, 0.3 + 1e-9);
        for (const LayoutDoor& d : l.doors) {
            EXPECT_GE(d.width_m, 0.8 - 1e-9);
            EXPECT_LE(d.width_m, 1.2 + 1e-9);
            EXPECT_LT(d.height_m, l.ceiling_m);
        }
        for (const LayoutSpace& s : l.spaces) {
            const Eigen::Vector2d size = s.box.sizes();
            if (s.kind == SpaceKind::Corridor) {
                EXPECT_GE(size.minCoeff(), 1.1 - 1e-9);
                EXPECT_LE(size.minCoeff(), 3.0 + 1e-9);
                EXPECT_LE(size.maxCoeff(), 40.0 + 1e-9);
            } else {
                EXPECT_GE(size.minCoeff(), 2.5 - 1e-9) << s.name;
            }
        }
    }
}

TEST(RandomBuildings, SpacesDoNotOverlapAndAllAreJoinedByDoors) {
    for (const RandomLayout& l : suite_layouts()) {
        SCOPED_TRACE("world " + std::to_string(l.seed));
        for (std::size_t i = 0; i < l.spaces.size(); ++i) {
            for (std::size_t j = i + 1; j < l.spaces.size(); ++j) {
                if (l.spaces[i].kind == SpaceKind::Corridor && l.spaces[j].kind == SpaceKind::Corridor) continue;
                const Eigen::AlignedBox2d overlap = l.spaces[i].box.intersection(l.spaces[j].box);
                EXPECT_TRUE(overlap.isEmpty() || overlap.volume() < 1e-9) << l.spaces[i].name << " " << l.spaces[j].name;
            }
        }
        // Corridor pieces touch one another; rooms hang on doors.
        std::map<int, std::set<int>> next;
        for (std::size_t i = 0; i < l.spaces.size(); ++i) {
            for (std::size_t j = 0; j < l.spaces.size(); ++j) {
                if (l.spaces[i].kind == SpaceKind::Corridor && l.spaces[j].kind == SpaceKind::Corridor &&
                    l.spaces[i].box.intersects(l.spaces[j].box)) {
                    next[i].insert(j);
                }
            }
        }
        for (const LayoutDoor& d : l.doors) {
            // The opening lies between the two spaces it names: it touches both.
            const Eigen::AlignedBox2d touch(d.opening.min().array() - 0.01, d.opening.max().array() + 0.01);
            EXPECT_TRUE(touch.intersects(l.spaces[d.space_a].box)) << l.spaces[d.space_a].name;
            EXPECT_TRUE(touch.intersects(l.spaces[d.space_b].box)) << l.spaces[d.space_b].name;
            next[d.space_a].insert(d.space_b), next[d.space_b].insert(d.space_a);
        }
        std::set<int> reached{0};
        std::vector<int> todo{0};
        while (!todo.empty()) {
            const int s = todo.back();
            todo.pop_back();
            for (int n : next[s]) {
                if (reached.insert(n).second) todo.push_back(n);
            }
        }
        EXPECT_EQ(reached.size(), l.spaces.size());
        EXPECT_GE(l.spaces.size(), 3u);
    }
}

TEST(RandomBuildings, TheSuiteHoldsEveryHardCase) {
    std::map<std::string, int> cases;
    std::set<CorridorShape> shapes;
    for (const RandomLayout& l : suite_layouts()) {
        shapes.insert(l.shape);
        const nlohmann::json c = layout_facts(l).at("cases");
        for (const auto& [name, value] : c.items()) {
            if (value.is_boolean() && value.get<bool>()) ++cases[name];
        }
        cases["underside"] += l.underside != Underside::None;
    }
    for (const char* name : {"floor_slab", "furniture_beside_door", "hall_wider_than_range", "corridor_over_30m",
                             "slanted_walls", "turned", "underside"}) {
        EXPECT_GE(cases[name], 2) << name;
    }
    EXPECT_EQ(shapes.size(), 4u);
}

// The written world, read back as any world is: the floor under the start is at z = 0, the
// ceiling at the layout's height above it, and the slab's bottom below.
TEST(RandomBuildings, TheStartStandsOnTheFloorUnderTheCeiling) {
    for (int w : {1, 2, 3, 4, 5, 6}) {
        SCOPED_TRACE("world " + std::to_string(w));
        const RandomLayout l = make_random_layout(w);
        const auto dir = testing::temp_dir("random_world");
        drivers::write_world_obj(dir, "building", make_random_building(l));
        const drivers::WorldMesh world = drivers::load_world(dir / "building.obj");
        const drivers::RayCaster caster(world);
        const Pose2 s = turned_start(l);
        const Eigen::Vector3f at(static_cast<float>(s.x_m), static_cast<float>(s.y_m), 1.0f);
        const auto down = caster.cast(at, -Eigen::Vector3f::UnitZ(), 10.0f);
        const auto up = caster.cast(at, Eigen::Vector3f::UnitZ(), 10.0f);
        ASSERT_TRUE(down && up);
        EXPECT_NEAR(down->distance_m, 1.0, 1e-3);
        EXPECT_NEAR(up->distance_m, l.ceiling_m - 1.0, 1e-3);
        EXPECT_LE(world.bounds().min().z(), -l.floor_thickness_m + 1e-3);
    }
}

}  // namespace
}  // namespace nbv::assets

namespace nbv::assets {
namespace {

// Issue 22: a floor slab with thickness, a base plate or beams below it made every pose refused
// ("clearance 0 m"), the floor being taken as the mesh's lowest point.
TEST(RandomBuildings, TheFloorIsFoundUnderTheStartNotAtTheLowestPoint) {
    int checked = 0;
    for (int w = 1; w <= kSuiteWorlds && checked < 4; ++w) {
        const RandomLayout l = make_random_layout(w);
        if (l.floor_thickness_m == 0.0 && l.underside == Underside::None) continue;
        SCOPED_TRACE("world " + std::to_string(w));
        ++checked;
        const auto dir = testing::temp_dir("slab_world");
        drivers::write_world_obj(dir, "building", make_random_building(l));
        drivers::WorldOptions options;
        options.start_xy = turned_start(l).translation();
        drivers::FloorEstimate floor;
        const drivers::WorldMesh world = drivers::load_world(dir / "building.obj", options, &floor);
        EXPECT_LT(world.bounds().min().z(), -0.01f);
        EXPECT_NEAR(floor.z_m, 0.0f, 1e-3f);
        EXPECT_EQ(floor.source, drivers::FloorSource::UnderStart);
        EXPECT_NEAR(world.floor_z(), 0.0f, 1e-3f);
        const drivers::ObstacleMap obstacles(world, 1.05);
        EXPECT_GE(obstacles.clearance_m(options.start_xy.value()), 0.4);
        options.floor_z_m = 0.25;  // given, it is taken as it is
        EXPECT_NEAR(drivers::load_world(dir / "building.obj", options).floor_z(), 0.25f, 1e-6f);
    }
    EXPECT_EQ(checked, 4);
}

}  // namespace
}  // namespace nbv::assets
