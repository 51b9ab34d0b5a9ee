#include "nbv/engine/planning/grid_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace nbv {
namespace {

constexpr int kMoves[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};

struct Open {
    float f;
    std::uint32_t index;
    bool operator>(const Open& o) const { return f > o.f || (f == o.f && index > o.index); }
};

// Runs Dijkstra (goal < 0) or A* toward goal; fills g (costs) and parent.
void search(const AttributedGrid& grid, const Eigen::Vector2i& start, int goal_index,
            std::vector<float>& g, std::vector<std::int32_t>& parent) {
    const int cols = grid.cols(), rows = grid.rows();
    const float cell = static_cast<float>(grid.config().cell_m);
    const float diagonal = cell * std::sqrt(2.0f);
    g.assign(static_cast<std::size_t>(cols) * rows, std::numeric_limits<float>::infinity());
    parent.assign(g.size(), -1);
    const auto heuristic = [&](int i) {
        if (goal_index < 0) return 0.0f;
        const int dx = std::abs(i % cols - goal_index % cols), dy = std::abs(i / cols - goal_index / cols);
        return cell * static_cast<float>(std::max(dx, dy) - std::min(dx, dy)) +
               diagonal * static_cast<float>(std::min(dx, dy));
    };
    std::priority_queue<Open, std::vector<Open>, std::greater<Open>> open;
    const int s = start.y() * cols + start.x();
    g[s] = 0.0f;
    open.push({heuristic(s), static_cast<std::uint32_t>(s)});
    while (!open.empty()) {
        const Open top = open.top();
        open.pop();
        const int i = static_cast<int>(top.index);
        if (top.f > g[i] + heuristic(i) + 1e-6f) continue;  // stale entry
        if (i == goal_index) return;
        const int c = i % cols, r = i / cols;
        for (int k = 0; k < 8; ++k) {
            const int nc = c + kMoves[k][0], nr = r + kMoves[k][1];
            if (!traversable(grid, nc, nr)) continue;
            // No corner cutting: a diagonal step needs both of its orthogonal neighbours.
            if (k >= 4 && (!traversable(grid, nc, r) || !traversable(grid, c, nr))) continue;
            const int j = nr * cols + nc;
            const float cost = g[i] + (k < 4 ? cell : diagonal);
            if (cost < g[j]) {
                g[j] = cost, parent[j] = i;
                open.push({cost + heuristic(j), static_cast<std::uint32_t>(j)});
            }
        }
    }
}

}  // namespace

bool traversable(const AttributedGrid& grid, int col, int row) {
    if (!grid.contains(col, row)) return false;
    const GridCell& cell = grid.at(col, row);
    return cell.is_ground && !cell.is_blocked;
}

GridPath plan_path(const AttributedGrid& grid, const Eigen::Vector2i& start, const Eigen::Vector2i& goal) {
    GridPath path;
    if (!grid.contains(start.x(), start.y())) {
        path.failure = "the start is outside the grid";
        return path;
    }
    if (!grid.contains(goal.x(), goal.y())) {
        path.failure = "the goal is outside the grid";
        return path;
    }
    if (!traversable(grid, goal.x(), goal.y())) {
        const GridCell& cell = grid.at(goal.x(), goal.y());
        path.failure = cell.points == 0 ? "the goal is unexplored"
                       : cell.is_wall   ? "the goal is a wall"
                       : !cell.is_ground ? "the goal holds a low obstacle"
                                         : "the goal is within the robot's radius of an obstacle";
        return path;
    }
    std::vector<float> g;
    std::vector<std::int32_t> parent;
    const int goal_index = goal.y() * grid.cols() + goal.x();
    search(grid, start, goal_index, g, parent);
    if (!std::isfinite(g[goal_index])) {
        path.failure = "no path: the goal is not connected to the start through free ground";
        return path;
    }
    for (int i = goal_index; i >= 0; i = parent[i]) path.cells.emplace_back(i % grid.cols(), i / grid.cols());
    std::reverse(path.cells.begin(), path.cells.end());
    path.length_m = g[goal_index];
    path.found = true;
    return path;
}

std::vector<float> path_lengths_from(const AttributedGrid& grid, const Eigen::Vector2i& start) {
    std::vector<float> g;
    std::vector<std::int32_t> parent;
    if (!grid.contains(start.x(), start.y())) {
        return std::vector<float>(static_cast<std::size_t>(grid.cols()) * grid.rows(),
                                  std::numeric_limits<float>::infinity());
    }
    search(grid, start, -1, g, parent);
    return g;
}

}  // namespace nbv
