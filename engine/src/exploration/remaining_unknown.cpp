#include "nbv/engine/exploration/remaining_unknown.hpp"

#include <cmath>
#include <deque>
#include <vector>

#include "nbv/engine/exploration/frontier_planner.hpp"

namespace nbv {

RemainingUnknown remaining_unknown(const AttributedGrid& grid, const Eigen::Vector2d& robot,
                                   const RemainingParams& params) {
    RemainingUnknown out;
    std::vector<int> labels;
    out.frontiers = label_frontiers(grid, params.min_frontier_cells, labels);
    if (out.frontiers == 0) return out;
    const double cell_m = grid.config().cell_m;
    // Cells within reach of a reachable one: a wave from every cell the robot can drive to.
    const int reach = static_cast<int>(std::ceil(params.reach_m / cell_m));
    std::deque<int> queue;
    if (const auto start = grid.cell_of(robot)) {
        const std::vector<float> costs = PathPlanner(grid, params.path).costs_from(*start);
        for (std::size_t i = 0; i < costs.size(); ++i) {
            if (std::isfinite(costs[i])) queue.push_back(static_cast<int>(i));
        }
    }
    const std::vector<int> steps = grid_wave(grid, reach, std::move(queue));
    std::vector<std::uint8_t> reachable(static_cast<std::size_t>(out.frontiers), 0);
    int cells = 0, reachable_cells = 0;
    for (std::size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] < 0) continue;
        ++cells;
        if (steps[i] > reach) continue;
        ++reachable_cells;
        reachable[static_cast<std::size_t>(labels[i])] = 1;
    }
    for (const std::uint8_t r : reachable) out.reachable_frontiers += r;
    out.frontier_m = cells * cell_m;
    out.reachable_frontier_m = reachable_cells * cell_m;
    return out;
}

}  // namespace nbv
