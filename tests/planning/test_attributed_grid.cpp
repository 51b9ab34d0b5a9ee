// The attributed 2D grid: direct and indirect attributes on exact points, growth, and keeping
// step with a scan map (incremental updates and the rebuild after a pose change).
#include <gtest/gtest.h>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "nbv/engine/planning/map_grid.hpp"
#include "synthetic_grids.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

// Points on a regular lattice of `step` over the rectangle at height z.
void fill(std::vector<Eigen::Vector3f>& out, float x0, float x1, float y0, float y1, float z,
          float step = 0.02f) {
    for (float x = x0; x <= x1; x += step) {
        for (float y = y0; y <= y1; y += step) out.emplace_back(x, y, z);
    }
}

TEST(AttributedGrid, DirectAndIndirectAttributes) {
    std::vector<Eigen::Vector3f> points;
    fill(points, 0.0f, 4.0f, 0.0f, 3.0f, 0.0f);                     // floor
    fill(points, 0.0f, 4.0f, 0.0f, 3.0f, 2.6f, 0.025f);              // ceiling (ignored)
    for (float z = 0; z <= 2.6f; z += 0.05f) fill(points, 3.9f, 3.95f, 0.0f, 3.0f, z);  // a wall
    fill(points, 1.0f, 1.04f, 1.0f, 1.04f, 2.1f);                    // a lintel alone: high only
    fill(points, 2.0f, 2.04f, 2.0f, 2.04f, 0.7f);                    // a low box top
    AttributedGrid grid(testing::wide_footprint());
    grid.add_points(points);
    grid.update_indirect();
    const auto cell = [&](double x, double y) {
        const auto c = grid.cell_of({x, y});
        EXPECT_TRUE(c.has_value()) << x << "," << y;
        return *c;
    };
    const Eigen::Vector2i floor = cell(0.5, 2.5), wall = cell(3.92, 1.5), lintel = cell(1.02, 1.02),
                          box = cell(2.02, 2.02), near_wall = cell(3.5, 1.5), far = cell(3.2, 1.5);
    EXPECT_TRUE(grid.explored(floor.x(), floor.y()));
    EXPECT_TRUE(grid.at(floor.x(), floor.y()).is_ground);
    EXPECT_FALSE(grid.has_high_obstacle(floor.x(), floor.y()));  // the ceiling is not an obstacle
    EXPECT_NEAR(grid.at(floor.x(), floor.y()).max_height_m, 2.6f, 1e-4f);
    EXPECT_TRUE(grid.at(wall.x(), wall.y()).is_wall);
    EXPECT_FALSE(grid.at(wall.x(), wall.y()).is_ground);
    EXPECT_TRUE(grid.has_high_obstacle(lintel.x(), lintel.y()));
    EXPECT_TRUE(grid.at(lintel.x(), lintel.y()).is_ground);  // passable under it
    EXPECT_FALSE(grid.at(lintel.x(), lintel.y()).is_wall);
    EXPECT_TRUE(grid.has_low_obstacle(box.x(), box.y()));
    EXPECT_FALSE(grid.at(box.x(), box.y()).is_wall);
    // Ground within 0.4 + 0.1 m of the wall (x = 3.9) is near an obstacle; 0.7 m away it is not.
    EXPECT_TRUE(grid.at(near_wall.x(), near_wall.y()).is_near_obstacle);
    EXPECT_FALSE(grid.at(far.x(), far.y()).is_near_obstacle);
    // Nothing was seen beyond the wall's points or outside the floor.
    const auto outside = grid.cell_of({-1.0, -1.0});
    ASSERT_TRUE(outside.has_value());  // the grid keeps a margin
    EXPECT_FALSE(grid.explored(outside->x(), outside->y()));
    EXPECT_FALSE(grid.cell_of({100.0, 0.0}).has_value());
}

// The ceiling is the highest surface seen around a cell, not a fixed height: a low ceiling is no
// lintel, and what hangs well below a high one is an obstacle.
TEST(AttributedGrid, TheCeilingIsFoundWhereverItIs) {
    const auto grid_under = [](float ceiling_z, float thing_z) {
        std::vector<Eigen::Vector3f> points;
        fill(points, 0.0f, 3.0f, 0.0f, 3.0f, 0.0f);                  // floor
        fill(points, 0.0f, 3.0f, 0.0f, 3.0f, ceiling_z, 0.025f);     // ceiling
        fill(points, 1.5f, 1.6f, 1.5f, 1.6f, thing_z, 0.01f);        // a lintel's underside or a lamp
        AttributedGrid grid;
        grid.add_points(points);
        grid.update_indirect();
        return grid;
    };
    for (const float ceiling : {2.3f, 2.4f, 2.6f, 3.5f}) {
        const AttributedGrid grid = grid_under(ceiling, ceiling - 0.3f);
        const Eigen::Vector2i room = *grid.cell_of({0.7, 0.7}), thing = *grid.cell_of({1.55, 1.55});
        EXPECT_FALSE(grid.has_high_obstacle(room.x(), room.y())) << "ceiling at " << ceiling;
        EXPECT_TRUE(grid.has_high_obstacle(thing.x(), thing.y())) << "0.3 m under a ceiling at " << ceiling;
    }
    // Within the band (noise, a tilt) it is ceiling still.
    const AttributedGrid grid = grid_under(2.5f, 2.42f);
    const Eigen::Vector2i thing = *grid.cell_of({1.55, 1.55});
    EXPECT_FALSE(grid.has_high_obstacle(thing.x(), thing.y()));
    EXPECT_THROW(AttributedGrid(GridConfig{.min_points = GridCell::kLowestHigh + 1}), std::invalid_argument);
}

TEST(AttributedGrid, TwoStrayPointsUnderALintelAreNoObstacle) {
    // Freiburg 52: a cell in a doorway's middle held 46 floor points, 187 of the lintel and 2
    // between 6 cm and 1.05 m (a mixed return behind a jamb's edge): with 2 points enough for an
    // obstacle it blocked the door and the room behind stayed unseen.
    const auto grid_with_low_points = [](int low) {
        std::vector<Eigen::Vector3f> points;
        fill(points, 0.0f, 1.0f, 0.0f, 1.0f, 0.0f);          // floor
        fill(points, 0.0f, 1.0f, 0.0f, 1.0f, 2.1f, 0.01f);   // a lintel over all of it
        for (int k = 0; k < low; ++k) points.emplace_back(0.51f, 0.51f, 0.3f + 0.2f * k);
        AttributedGrid grid;
        grid.add_points(points);
        grid.update_indirect();
        const Eigen::Vector2i c = *grid.cell_of({0.51, 0.51});
        return grid.has_low_obstacle(c.x(), c.y());
    };
    EXPECT_FALSE(grid_with_low_points(2));
    EXPECT_TRUE(grid_with_low_points(GridConfig{}.min_points));
}

TEST(AttributedGrid, GrowingKeepsCellsInPlace) {
    AttributedGrid grid;
    std::vector<Eigen::Vector3f> a;
    fill(a, 0.0f, 1.0f, 0.0f, 1.0f, 0.5f);
    grid.add_points(a);
    const Eigen::Vector2d probe(0.51, 0.52);
    const GridCell before = grid.at(grid.cell_of(probe)->x(), grid.cell_of(probe)->y());
    const Eigen::Vector2d center_before = grid.cell_center(grid.cell_of(probe)->x(), grid.cell_of(probe)->y());
    grid.add_points({Eigen::Vector3f(-20, 15, 0), Eigen::Vector3f(30, -12, 0)});
    const auto c = grid.cell_of(probe);
    ASSERT_TRUE(c.has_value());
    EXPECT_TRUE(grid.cell_center(c->x(), c->y()).isApprox(center_before, 1e-9));
    EXPECT_EQ(grid.at(c->x(), c->y()).points, before.points);
    EXPECT_EQ(grid.at(c->x(), c->y()).low_points, before.low_points);
    EXPECT_TRUE(grid.cell_of({-20.0, 15.0}).has_value());
    EXPECT_TRUE(grid.cell_of({30.0, -12.0}).has_value());
    EXPECT_THROW(AttributedGrid(GridConfig{.cell_m = 0.0}), std::invalid_argument);
}

bool same_cells(const AttributedGrid& a, const AttributedGrid& b) {
    // Compare over a's explored cells by map position (the extents may differ).
    int compared = 0;
    for (int r = 0; r < a.rows(); ++r) {
        for (int c = 0; c < a.cols(); ++c) {
            const GridCell& x = a.at(c, r);
            const auto other = b.cell_of(a.cell_center(c, r));
            if (!other) {
                if (x.points) return false;
                continue;
            }
            const GridCell& y = b.at(other->x(), other->y());
            if (x.points != y.points || x.low_points != y.low_points || x.high_points != y.high_points ||
                x.is_wall != y.is_wall || x.is_ground != y.is_ground ||
                x.is_near_obstacle != y.is_near_obstacle) {
                return false;
            }
            compared += x.points > 0;
        }
    }
    return compared > 1000;
}

// Two images of a 6 x 5 m room added to `map`; after each, `tracked` is updated (and reports it).
void scan_box_room(ScanMap& map, MapGrid& tracked, std::vector<MapGrid::Update>& updates) {
    const drivers::WorldMesh world = testing::box_room(6.0f, 5.0f, 2.6f);
    const RobotDescription robot;
    for (const Pose2 pose : {Pose2{2.0, 2.0, 0.3}, Pose2{4.0, 3.0, 1.9}}) {
        drivers::SimulatedRobot sim(world, pose, robot);
        const ProcessedScan scan = process_depth_image(sim.scanner().acquire().image, sim.camera().capture(), robot);
        map.add_scan("s", surfels_from_mesh(scan.mesh), pose.to_isometry() * robot.T_robot_scanner);
        updates.push_back(tracked.update(map));
    }
}

TEST(MapGrid, FollowsTheMapIncrementallyAndRebuildsWhenPosesMove) {
    ScanMap map;
    MapGrid tracked;
    std::vector<MapGrid::Update> updates;
    scan_box_room(map, tracked, updates);
    EXPECT_EQ(updates, std::vector<MapGrid::Update>(2, MapGrid::Update::Incremental));
    EXPECT_EQ(tracked.update(map), MapGrid::Update::UpToDate);
    MapGrid fresh;
    fresh.update(map);
    EXPECT_TRUE(same_cells(tracked.grid(), fresh.grid()));

    // The room's walls are walls, its middle is ground away from obstacles.
    const AttributedGrid& g = tracked.grid();
    const auto wall = g.cell_of({0.02, 2.5}), middle = g.cell_of({3.0, 1.2});
    ASSERT_TRUE(wall && middle);
    EXPECT_TRUE(g.at(wall->x(), wall->y()).is_wall);
    EXPECT_TRUE(g.at(middle->x(), middle->y()).is_ground);
    EXPECT_FALSE(g.at(middle->x(), middle->y()).is_near_obstacle);

    // Loop closing moves a pose: the grid is rebuilt to the new poses.
    std::vector<Eigen::Isometry3d> poses = map.poses();
    poses[1].translation().x() += 0.5;
    map.set_poses(poses);
    EXPECT_EQ(tracked.update(map), MapGrid::Update::Rebuilt);
    MapGrid moved;
    moved.update(map);
    EXPECT_TRUE(same_cells(tracked.grid(), moved.grid()));
    EXPECT_FALSE(same_cells(tracked.grid(), fresh.grid()));
}

}  // namespace
}  // namespace nbv

namespace nbv {
namespace {

TEST(AttributedGrid, FloorBeamsMarkTheFloorTheyPassedOverFree) {
    // A scanner 0.85 m above the floor sees floor points 4 m and 6 m ahead; between them nothing.
    Eigen::Isometry3d T_map_scan = Eigen::Isometry3d::Identity();
    T_map_scan.translation() = Eigen::Vector3d(0.0, 0.0, 0.85);
    const std::vector<Eigen::Vector3f> points = {{4.0f, 0.0f, -0.85f}, {6.0f, 0.0f, -0.85f}};
    AttributedGrid grid;
    grid.add_image(points, T_map_scan);
    grid.update_indirect();
    const auto at = [&](double x) { return grid.at(grid.cell_of({x, 0.0})->x(), grid.cell_of({x, 0.0})->y()); };
    // The beam to the point at 4 m runs below 6 cm from 3.72 m on: free floor there, no point.
    EXPECT_TRUE(at(3.8).seen_free);
    EXPECT_EQ(at(3.8).points, 0);
    EXPECT_TRUE(at(3.8).is_ground);
    EXPECT_FALSE(at(3.5).is_explored());  // higher up: a low obstacle could stand there
    EXPECT_TRUE(at(5.7).seen_free);       // the beam to 6 m: from 5.58 m on
    EXPECT_FALSE(at(5.0).is_explored());
}

TEST(AttributedGrid, WhereTheRobotStoodNothingLowIs) {
    std::vector<Eigen::Vector3f> points;
    testing::add_floor(points, 0.0f, 3.0f, 0.0f, 3.0f);
    for (float z = 0.1f; z < 0.5f; z += 0.05f) points.emplace_back(1.5f, 1.5f, z);  // its own body
    AttributedGrid grid;
    grid.add_points(points);
    grid.update_indirect();
    const auto c = *grid.cell_of({1.5, 1.5});
    ASSERT_TRUE(grid.has_low_obstacle(c.x(), c.y()));
    grid.mark_driven({1.5, 1.5}, 0.4);
    grid.update_indirect();
    EXPECT_FALSE(grid.has_low_obstacle(c.x(), c.y()));
    EXPECT_TRUE(grid.at(c.x(), c.y()).is_ground);
    EXPECT_FALSE(grid.at(c.x(), c.y()).is_blocked);
}

TEST(AttributedGrid, AJambAtTheFootprintsEdgeOutlivesTheEstimatedFootprint) {
    // The robot stood (by its estimate) at (1.5, 1.5) with a 0.4 m footprint; a door jamb's
    // points lie 0.36 m away, inside the estimated footprint but within its error margin
    // (5 cm): the true footprint passed it, the jamb stays.
    std::vector<Eigen::Vector3f> points;
    testing::add_floor(points, 0.0f, 3.0f, 0.0f, 3.0f);
    for (float z = 0.1f; z < 0.9f; z += 0.05f) points.emplace_back(1.86f, 1.51f, z), points.emplace_back(1.61f, 1.51f, z);
    GridConfig margin;
    margin.driven_clear_margin_m = 0.05;
    AttributedGrid grid(margin);
    grid.add_points(points);
    grid.mark_driven({1.5, 1.5}, 0.4);
    grid.update_indirect();
    const auto jamb = *grid.cell_of({1.86, 1.51}), body = *grid.cell_of({1.61, 1.51});
    EXPECT_TRUE(grid.at(jamb.x(), jamb.y()).driven);
    EXPECT_TRUE(grid.has_low_obstacle(jamb.x(), jamb.y()));
    EXPECT_FALSE(grid.has_low_obstacle(body.x(), body.y()));  // well inside: its own body

    // Without the margin (the default) the whole estimated footprint is trusted.
    GridConfig no_margin;
    AttributedGrid trusting(no_margin);
    trusting.add_points(points);
    trusting.mark_driven({1.5, 1.5}, 0.4);
    trusting.update_indirect();
    EXPECT_FALSE(trusting.has_low_obstacle(jamb.x(), jamb.y()));

    no_margin.driven_clear_margin_m = -0.1;
    EXPECT_THROW(AttributedGrid{no_margin}, std::invalid_argument);
}

TEST(AttributedGrid, ABumpIsALowObstacleWhereverTheRobotStood) {
    std::vector<Eigen::Vector3f> points;
    testing::add_floor(points, 0.0f, 3.0f, 0.0f, 3.0f);
    AttributedGrid grid(testing::wide_footprint());
    grid.add_points(points);
    grid.mark_driven({1.5, 1.5}, 0.4);
    grid.mark_bump({1.6, 1.5});
    grid.update_indirect();
    const auto bump = *grid.cell_of({1.6, 1.5}), beside = *grid.cell_of({1.6 + 0.3, 1.5});
    EXPECT_TRUE(grid.has_low_obstacle(bump.x(), bump.y()));
    EXPECT_FALSE(grid.at(bump.x(), bump.y()).is_ground);
    EXPECT_TRUE(grid.at(beside.x(), beside.y()).is_blocked);  // within the radius of it
}

TEST(MapGrid, KeepsBumpsThroughARebuild) {
    ScanMap map;
    MapGrid tracked;
    std::vector<MapGrid::Update> updates;
    scan_box_room(map, tracked, updates);
    const Eigen::Vector2d bump(3.0, 2.5);
    const auto c = *tracked.grid().cell_of(bump);
    ASSERT_TRUE(tracked.grid().at(c.x(), c.y()).is_ground);
    tracked.add_bump(bump);
    EXPECT_TRUE(tracked.grid().has_low_obstacle(c.x(), c.y()));
    std::vector<Eigen::Isometry3d> poses = map.poses();
    poses[1].translation().x() += 0.05;
    map.set_poses(poses);
    ASSERT_EQ(tracked.update(map), MapGrid::Update::Rebuilt);
    const auto after = *tracked.grid().cell_of(bump);
    EXPECT_TRUE(tracked.grid().has_low_obstacle(after.x(), after.y()));
    EXPECT_FALSE(tracked.grid().at(after.x(), after.y()).is_ground);
}

}  // namespace
}  // namespace nbv
