// Paths on the attributed grid: through a door, around obstacles, never through a wall, with
// the reason when there is none.
#include <gtest/gtest.h>

#include <cmath>

#include "nbv/engine/planning/grid_path.hpp"
#include "synthetic_grids.hpp"

namespace nbv {
namespace {

// Two rooms 4 x 4 m side by side (x 0-4 and 4-8), a wall at x = 4 with a door 0.9 m wide at
// y 1.55-2.45 when `open` (the built-in building's doors: 5 cm to spare each side of the robot).
AttributedGrid two_rooms(bool open) {
    std::vector<Eigen::Vector3f> points;
    testing::add_floor(points, 0.0f, 8.0f, 0.0f, 4.0f);
    const auto wall = [&](float x0, float x1, float y0, float y1) { testing::add_wall(points, x0, x1, y0, y1); };
    wall(0.0f, 8.0f, 0.0f, 0.04f);
    wall(0.0f, 8.0f, 3.96f, 4.0f);
    wall(0.0f, 0.04f, 0.0f, 4.0f);
    wall(7.96f, 8.0f, 0.0f, 4.0f);
    wall(3.98f, 4.02f, 0.0f, 1.55f);
    wall(3.98f, 4.02f, 2.45f, 4.0f);
    if (!open) wall(3.98f, 4.02f, 1.55f, 2.45f);
    AttributedGrid grid;
    grid.add_points(points);
    grid.update_indirect();
    return grid;
}

TEST(GridPath, GoesThroughTheDoorOnFreeCells) {
    const AttributedGrid grid = two_rooms(true);
    const Eigen::Vector2i start = *grid.cell_of({1.0, 3.0}), goal = *grid.cell_of({7.0, 1.0});
    const GridPath path = plan_path(grid, start, goal);
    ASSERT_TRUE(path.found) << path.failure;
    EXPECT_EQ(path.cells.front(), start);
    EXPECT_EQ(path.cells.back(), goal);
    bool crossed_in_door = false;
    for (std::size_t k = 0; k < path.cells.size(); ++k) {
        const Eigen::Vector2i& c = path.cells[k];
        ASSERT_TRUE(traversable(grid, c.x(), c.y()));
        if (k > 0) {
            ASSERT_LE((c - path.cells[k - 1]).cwiseAbs().maxCoeff(), 1);
        }
        const Eigen::Vector2d xy = grid.cell_center(c.x(), c.y());
        if (std::abs(xy.x() - 4.0) < 0.05) crossed_in_door = xy.y() > 1.55 && xy.y() < 2.45;
    }
    EXPECT_TRUE(crossed_in_door);
    // At least the straight line; at most the two legs to the door's free middle (y = 2) in
    // 8-connected steps (octile length of a 3 x 1 m leg: 2 + sqrt 2 m), plus a cell or two.
    EXPECT_GT(path.length_m, std::hypot(6.0, 2.0));
    EXPECT_LT(path.length_m, 2 * (2.0 + std::sqrt(2.0)) + 0.1);
    // The lengths to all cells agree with the path.
    const std::vector<float> lengths = path_lengths_from(grid, start);
    EXPECT_NEAR(lengths[static_cast<std::size_t>(goal.y()) * grid.cols() + goal.x()], path.cost, 1e-3);
    EXPECT_GE(path.cost, path.length_m - 1e-6);
}

TEST(GridPath, SaysWhyThereIsNone) {
    const AttributedGrid closed = two_rooms(false);
    const Eigen::Vector2i start = *closed.cell_of({1.0, 3.0});
    const GridPath blocked = plan_path(closed, start, *closed.cell_of({7.0, 1.0}));
    EXPECT_FALSE(blocked.found);
    EXPECT_NE(blocked.failure.find("not connected"), std::string::npos) << blocked.failure;
    EXPECT_NE(plan_path(closed, start, *closed.cell_of({0.02, 2.0})).failure.find("a wall"), std::string::npos);
    EXPECT_NE(plan_path(closed, start, *closed.cell_of({0.3, 2.0})).failure.find("robot's radius"), std::string::npos);
    EXPECT_NE(plan_path(closed, start, *closed.cell_of({-2.0, 2.0})).failure.find("unexplored"), std::string::npos);
    EXPECT_NE(plan_path(closed, start, {-5, -5}).failure.find("outside"), std::string::npos);
    const std::vector<float> lengths = path_lengths_from(closed, start);
    const Eigen::Vector2i other = *closed.cell_of({7.0, 1.0});
    EXPECT_TRUE(std::isinf(lengths[static_cast<std::size_t>(other.y()) * closed.cols() + other.x()]));
}

}  // namespace
}  // namespace nbv
