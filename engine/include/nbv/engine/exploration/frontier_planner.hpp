#pragma once
// The baseline: nearest-frontier exploration (Yamauchi 1997) on the same attributed grid. A
// frontier cell is unexplored and borders explored ground; frontier cells that touch form a
// frontier, kept when it has at least min_frontier_cells. The robot drives to the nearest
// reachable place (by path) within goal_reach_m of a kept frontier and takes a full 360 deg set
// of images there (ring_images, 360/n apart). Finished when no kept frontier can be reached.
#include <deque>

#include "nbv/engine/exploration/exploration_planner.hpp"
#include "nbv/engine/planning/grid_path.hpp"

namespace nbv {

struct FrontierParams {
    int ring_images = 3;             ///< images per goal, 360/n apart (a full set with a 180 deg cone)
    int min_frontier_cells = 16;     ///< smaller frontiers are noise (the robot's width at 5 cm cells)
    double goal_reach_m = 1.0;       ///< a goal lies within this of its frontier
    double min_goal_separation_m = 0.6;  ///< from earlier goals
    /// Frontier cells this close to a goal that stay unexplored after its images are given up
    /// (seen from nearby and still unknown: the scanner cannot see them).
    double give_up_radius_m = 1.5;
    int max_failures = 2;
    double blacklist_radius_m = 0.5;
    PathParams path{};
};

class FrontierPlanner final : public ExplorationPlanner {
public:
    explicit FrontierPlanner(FrontierParams params = {});

    std::string name() const override { return "frontier"; }
    Proposal propose(const AttributedGrid& grid, const Pose2& robot) override;
    void report(const Proposal& proposal, const Outcome& outcome) override;
    PlannerCheckpoint checkpoint() const override;
    void restore(const PlannerCheckpoint& checkpoint) override;

private:
    // spaces() and doors() stay empty: the baseline knows no rooms and drives through doors
    // like anywhere else.
    FrontierParams params_;
    std::vector<Eigen::Vector2d> goals_;
    std::vector<Eigen::Vector2d> given_up_;  ///< frontier cells' centres (map frame)
    bool give_up_pending_ = false;           ///< after a goal's images, at the next proposal
};

/// Frontier cells (unexplored, 4-adjacent to explored ground, not `excluded`) grouped into
/// 8-connected frontiers of at least min_cells; one label per cell (-1: none), and the number
/// of frontiers. `excluded` (optional) has one byte per cell.
int label_frontiers(const AttributedGrid& grid, int min_cells, std::vector<int>& labels,
                    const std::vector<std::uint8_t>& excluded = {});

/// A breadth-first wave over the grid's cells (8-connected, one step per cell) from the cells in
/// `queue` (indices row * cols + col), out to `reach` steps: the steps to each cell (INT_MAX
/// where it did not reach). Where `carry` is given (one value per cell), each cell reached takes
/// the value of the cell it was reached from.
std::vector<int> grid_wave(const AttributedGrid& grid, int reach, std::deque<int> queue,
                           std::vector<int>* carry = nullptr);

}  // namespace nbv
