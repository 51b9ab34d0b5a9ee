// Paths on the attributed grid: through a door, around obstacles, never through a wall, with
// the reason when there is none.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nbv/engine/planning/grid_path.hpp"
#include "synthetic_grids.hpp"

namespace nbv {
namespace {

// Two rooms side by side with a door 0.9 m wide (the built-in building's doors: 5 cm to spare
// each side of the robot), or with the wall closed (an opening 0 m wide).
AttributedGrid two_rooms(bool open) { return testing::rooms_with_opening(open ? 0.9f : 0.0f, false); }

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

TEST(GridPath, ASegmentThroughTheDoorMustKeepToItsMiddle) {
    // The 0.9 m door spans y 1.55..2.45 in the wall at x = 4. Straight through its middle (the
    // clearance ridge) passes; the same line 3 cm off the middle, or crossing the door at an
    // angle, comes closer to a jamb than the middle's clearance allows (the nearest cell's
    // value would not tell: a cell is 5 cm).
    const AttributedGrid grid = two_rooms(true);
    const PathPlanner planner(grid);
    double middle_y = 0.0;
    float middle = 0.0f;
    for (double y = 1.6; y <= 2.4; y += grid.config().cell_m) {
        const Eigen::Vector2i c = *grid.cell_of({4.0, y});
        if (planner.clearance_m(c.x(), c.y()) > middle) middle = planner.clearance_m(c.x(), c.y()), middle_y = grid.cell_center(c.x(), c.y()).y();
    }
    EXPECT_NEAR(middle_y, 2.0, 0.05);
    EXPECT_NEAR(middle, 0.45, 0.03);
    EXPECT_NEAR(planner.interpolated_clearance_m({4.0, middle_y}), middle, 1e-4);
    EXPECT_NEAR(planner.interpolated_clearance_m({4.0, middle_y + 0.02}), middle - 0.02, 1e-3);
    const float need = middle - 0.01f;
    EXPECT_TRUE(planner.segment_passable({3.0, middle_y}, {5.0, middle_y}, need));
    EXPECT_FALSE(planner.segment_passable({3.0, middle_y + 0.03}, {5.0, middle_y + 0.03}, need));
    EXPECT_FALSE(planner.segment_passable({3.0, middle_y - 0.2}, {5.0, middle_y + 0.2}, need));
    // The waypoints of a path through the door cross it on its middle line.
    const GridPath path = plan_path(grid, *grid.cell_of({2.0, 3.5}), *grid.cell_of({6.0, 0.6}));
    ASSERT_TRUE(path.found) << path.failure;
    const std::vector<Eigen::Vector2d> points = planner.waypoints(path);
    for (std::size_t k = 1; k < points.size(); ++k) {
        const Eigen::Vector2d a = points[k - 1], b = points[k];
        for (double t = 0; t <= 1.0; t += 0.01) {
            const Eigen::Vector2d p = a + t * (b - a);
            if (std::abs(p.x() - 4.0) < 0.05) {
                EXPECT_NEAR(p.y(), middle_y, 0.015) << "at x " << p.x();
            }
        }
    }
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

namespace nbv {
namespace {

TEST(GridPath, OutOfAStartThatIsNotPassableTheFirstWaypointIsThePathsNextCell) {
    // The robot stands 0.403 m from a bump (8 cells east, 1 north of it): clear of its radius but
    // not of the safety margin, so its cell is not passable while the next cell east is. The
    // drive starts from the robot itself, so the first straight segment must start at the next
    // cell, not aim from the robot at a far waypoint planned from that cell (grazing the bump).
    AttributedGrid grid = testing::rooms_with_opening(0.9f, true);
    const Eigen::Vector2i bump_cell = *grid.cell_of({1.01, 1.51});
    const Eigen::Vector2d bump = grid.cell_center(bump_cell.x(), bump_cell.y());
    grid.mark_bump(bump);
    grid.update_indirect();
    const PathPlanner planner(grid);
    const Eigen::Vector2i start = bump_cell + Eigen::Vector2i(8, 1);
    ASSERT_FALSE(planner.passable(start.x(), start.y()));
    ASSERT_FALSE(grid.at(start.x(), start.y()).is_blocked);
    const GridPath path = planner.plan(start, *grid.cell_of({2.8, 3.0}));
    ASSERT_TRUE(path.found) << path.failure;
    ASSERT_GE(path.cells.size(), 3u);
    ASSERT_TRUE(planner.passable(path.cells[1].x(), path.cells[1].y()));
    const std::vector<Eigen::Vector2d> waypoints = planner.waypoints(path);
    ASSERT_GE(waypoints.size(), 3u);
    EXPECT_TRUE(waypoints[1].isApprox(grid.cell_center(path.cells[1].x(), path.cells[1].y())));
    EXPECT_TRUE(waypoints.back().isApprox(grid.cell_center(path.cells.back().x(), path.cells.back().y())));
}

TEST(GridPath, ClearanceIsTheDistanceToTheNearestLowObstacleOrUnexploredCell) {
    const AttributedGrid grid = testing::rooms_with_opening(0.9f, true);
    const std::vector<float> field = clearance_field(grid);
    // Brute force over all hazard cells, at a sample of cells.
    for (int r = 0; r < grid.rows(); r += 7) {
        for (int c = 0; c < grid.cols(); c += 5) {
            double best = std::numeric_limits<double>::infinity();
            for (int rr = 0; rr < grid.rows(); ++rr) {
                for (int cc = 0; cc < grid.cols(); ++cc) {
                    if (grid.explored(cc, rr) && !grid.has_low_obstacle(cc, rr)) continue;
                    best = std::min(best, (grid.cell_center(cc, rr) - grid.cell_center(c, r)).norm());
                }
            }
            ASSERT_NEAR(field[static_cast<std::size_t>(r) * grid.cols() + c], best, 1e-4) << c << ", " << r;
        }
    }
}

TEST(GridPath, NearObstaclesOnlyTheMiddleOfAPassageIsPassable) {
    {
        // An opening only 0.8 m wide: the centre fits by the grid (radius 0.4 m) but keeps no
        // safety margin; only its middle, the ridge of the clearance, is passable.
        const AttributedGrid tight = testing::rooms_with_opening(0.8f, true);
        const PathPlanner planner(tight);
        const int col = tight.cell_of({4.0, 2.0})->x();
        int passable = 0, middle = -1;
        for (int r = tight.cell_of({4.0, 1.5})->y(); r <= tight.cell_of({4.0, 2.4})->y(); ++r) {
            if (!planner.passable(col, r)) continue;
            ++passable, middle = r;
            EXPECT_LT(planner.clearance_m(col, r), 0.45f);
        }
        EXPECT_GE(passable, 1);
        EXPECT_LE(passable, 2);
        EXPECT_NEAR(tight.cell_center(col, middle).y(), 1.95, 0.05);
    }
    const AttributedGrid grid = testing::rooms_with_opening(0.9f, true);  // opening y 1.55-2.45 at x 4
    const PathPlanner planner(grid);
    // Beside a wall, the robot's radius but not the safety margin away: not passable (no ridge
    // there), although its centre would fit by the grid.
    const int col = grid.cell_of({2.0, 1.0})->x();
    int beside = -1;
    for (int r = 0; r < grid.rows() && beside < 0; ++r) {
        if (traversable(grid, col, r)) beside = r;
    }
    ASSERT_GE(beside, 0);
    EXPECT_LT(planner.clearance_m(col, beside), 0.45f);
    EXPECT_FALSE(planner.passable(col, beside));
    // A path from room to room: its waypoints are joined by passable straight segments and it
    // crosses the opening within a cell of its middle.
    const GridPath path = planner.plan(*grid.cell_of({2.0, 3.0}), *grid.cell_of({6.0, 1.0}));
    ASSERT_TRUE(path.found) << path.failure;
    EXPECT_GE(path.cost, path.length_m);
    const std::vector<Eigen::Vector2d> points = planner.waypoints(path);
    ASSERT_GE(points.size(), 2u);
    bool crossed = false;
    for (std::size_t k = 1; k < points.size(); ++k) {
        const Eigen::Vector2d a = points[k - 1], b = points[k];
        for (double t = 0.0; t <= 1.0; t += 0.01) {
            const Eigen::Vector2d p = a + t * (b - a);
            const auto cell = grid.cell_of(p);
            ASSERT_TRUE(cell);
            if (k > 1 || t > 0.2) {
                ASSERT_TRUE(planner.passable(cell->x(), cell->y())) << p.transpose();
            }
            if (std::abs(p.x() - 4.0) < 0.01) {
                crossed = true;
                EXPECT_NEAR(p.y(), 2.0, 0.06);
            }
        }
    }
    EXPECT_TRUE(crossed);
}

}  // namespace
}  // namespace nbv
