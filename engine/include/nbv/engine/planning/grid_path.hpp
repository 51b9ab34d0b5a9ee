#pragma once
// Paths for the robot on the attributed grid: A* over the cells its centre may occupy (isGround
// and farther than the robot's radius from any low obstacle, so the footprint stays clear),
// 8-connected without cutting corners, step costs in metres.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "nbv/engine/planning/attributed_grid.hpp"

namespace nbv {

struct GridPath {
    bool found = false;
    std::string failure;               ///< why not, when not found
    std::vector<Eigen::Vector2i> cells;  ///< start to goal (col, row)
    double length_m = 0.0;
};

/// Whether the robot's centre may stand in the cell.
bool traversable(const AttributedGrid& grid, int col, int row);

/// The shortest path from start to goal. The start cell itself need not be traversable (the
/// robot is where it is); the goal must be.
GridPath plan_path(const AttributedGrid& grid, const Eigen::Vector2i& start, const Eigen::Vector2i& goal);

/// Path lengths (m) from start to every cell (infinity where unreachable), one Dijkstra: the
/// path length part of a view's quality for all candidates at once.
std::vector<float> path_lengths_from(const AttributedGrid& grid, const Eigen::Vector2i& start);

}  // namespace nbv
