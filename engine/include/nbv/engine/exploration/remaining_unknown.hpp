#pragma once
// What unknown space a mission leaves behind: the frontiers of the attributed grid (unexplored
// cells beside explored ground, label_frontiers) and which of them the robot could drive up to.
// A mission Finished because no reachable view has gain above its threshold may still leave
// reachable frontiers (seen at a grazing angle, behind clutter); the summary reports them.
#include <Eigen/Core>

#include "nbv/engine/planning/attributed_grid.hpp"
#include "nbv/engine/planning/grid_path.hpp"

namespace nbv {

struct RemainingParams {
    /// Frontiers with fewer cells are noise (the frontier baseline's min_frontier_cells: the
    /// 0.8 m robot's width at 5 cm cells).
    int min_frontier_cells = 16;
    /// A frontier is reachable where a cell the robot can drive to lies within this of it (the
    /// frontier baseline's goal_reach_m).
    double reach_m = 1.0;
    PathParams path{};
};

struct RemainingUnknown {
    int frontiers = 0;                  ///< of at least min_frontier_cells
    double frontier_m = 0.0;            ///< their cells times the cell size: a length along the edge
    int reachable_frontiers = 0;        ///< those with a reachable cell within reach_m
    double reachable_frontier_m = 0.0;  ///< the cells of those within reach_m of a reachable cell
};

/// The frontiers left on `grid`, and those the robot at `robot` (map frame) could reach: by path
/// over the cells its footprint fits (PathPlanner), anywhere on the grid.
RemainingUnknown remaining_unknown(const AttributedGrid& grid, const Eigen::Vector2d& robot,
                                   const RemainingParams& params = {});

}  // namespace nbv
