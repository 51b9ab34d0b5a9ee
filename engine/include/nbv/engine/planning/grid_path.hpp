#pragma once
// Paths for the robot on the attributed grid: A* over the cells its centre may occupy (isGround
// and farther than the robot's radius from any low obstacle, so the footprint stays clear),
// 8-connected without cutting corners. A step costs its length in metres, more where the cell is
// near an obstacle or unexplored space (PathParams), so paths keep to the middle of doors and
// passages where the robot has room for error.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "nbv/engine/planning/attributed_grid.hpp"

namespace nbv {

struct PathParams {
    /// Cells nearer than this to a low obstacle or unexplored space cost more ...
    double preferred_clearance_m = 0.75;
    /// ... up to (1 + clearance_penalty) times their length at the robot's radius.
    double clearance_penalty = 12.0;
    /// The grid's distances are between cell centres, so the true ones may be up to half a cell
    /// diagonal smaller: cells closer than the robot's radius plus this margin to a low obstacle
    /// are passable only on the ridge of the clearance (the middle of a door or passage), where
    /// the discretisation errors of both sides cancel.
    double safety_margin_m = 0.05;
};

struct GridPath {
    bool found = false;
    std::string failure;               ///< why not, when not found
    std::vector<Eigen::Vector2i> cells;  ///< start to goal (col, row)
    double length_m = 0.0;             ///< metres along the cells
    double cost = 0.0;                 ///< length weighted by the clearance penalty
};

/// Whether the robot's centre may stand in the cell (free ground beyond its radius of low
/// obstacles; PathPlanner keeps a margin beyond that).
bool traversable(const AttributedGrid& grid, int col, int row);

/// Distance (m) of every cell's centre to the nearest cell with a low obstacle or unexplored
/// (exact Euclidean distance transform of cell centres).
std::vector<float> clearance_field(const AttributedGrid& grid);

/// Plans on one grid; precomputes its clearance field. `forbidden` (optional, one byte per
/// cell, non-zero = may not be entered) restricts the search, for example to one room.
class PathPlanner {
public:
    explicit PathPlanner(const AttributedGrid& grid, PathParams params = {},
                         std::vector<std::uint8_t> forbidden = {});

    /// The cheapest path from start to goal. The start cell itself need not be traversable (the
    /// robot is where it is); the goal must be.
    GridPath plan(const Eigen::Vector2i& start, const Eigen::Vector2i& goal) const;
    /// Path costs from start to every cell (infinity where unreachable), one Dijkstra: the path
    /// part of a view's quality for all candidates at once.
    std::vector<float> costs_from(const Eigen::Vector2i& start) const;
    /// The path as straight segments (map frame, start to goal): a segment replaces the cells it
    /// spans where every cell along it is traversable and keeps the clearance the cells had.
    /// From a start cell that is not passable, the cells up to the first passable one are
    /// waypoints each.
    std::vector<Eigen::Vector2d> waypoints(const GridPath& path) const;

    /// Whether every cell along the straight segment a -> b (map frame) is passable, with at least
    /// min_clearance_m of clearance.
    bool segment_passable(const Eigen::Vector2d& a, const Eigen::Vector2d& b, float min_clearance_m = 0.0f) const;

    float clearance_m(int col, int row) const { return clearance_[index(col, row)]; }
    /// The clearance at a point, interpolated between cell centres.
    float interpolated_clearance_m(const Eigen::Vector2d& xy) const;
    bool passable(int col, int row) const;

private:
    std::size_t index(int col, int row) const { return static_cast<std::size_t>(row) * grid_.cols() + col; }
    void search(const Eigen::Vector2i& start, int goal_index, std::vector<float>& g,
                std::vector<std::int32_t>& parent) const;

    const AttributedGrid& grid_;
    PathParams params_;
    std::vector<std::uint8_t> forbidden_;
    std::vector<float> clearance_;
    std::vector<float> step_factor_;  ///< per cell: 1 + penalty
    std::vector<std::uint8_t> passable_;
};

/// One-off plan with default parameters (see PathPlanner::plan).
GridPath plan_path(const AttributedGrid& grid, const Eigen::Vector2i& start, const Eigen::Vector2i& goal);

/// Path costs from start with default parameters (see PathPlanner::costs_from).
std::vector<float> path_lengths_from(const AttributedGrid& grid, const Eigen::Vector2i& start);

}  // namespace nbv
