#include "nbv/engine/planning/grid_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace nbv {
namespace {

constexpr int kMoves[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kRidgeSag_m = 0.01;

struct Open {
    float f;
    std::uint32_t index;
    bool operator>(const Open& o) const { return f > o.f || (f == o.f && index > o.index); }
};

// Felzenszwalb & Huttenlocher's 1D squared distance transform: d[q] = min_p (q - p)^2 + f[p],
// with f 0 at sites and kFar elsewhere (finite, so that the parabolas' intersections are).
constexpr float kFar = 1e12f;
void distance_transform_1d(const std::vector<float>& f, std::vector<float>& d, std::vector<int>& v,
                           std::vector<float>& z) {
    const int n = static_cast<int>(f.size());
    int k = 0;
    v[0] = 0, z[0] = -kInf, z[1] = kInf;
    for (int q = 1; q < n; ++q) {
        float s = 0.0f;
        while (true) {
            const int p = v[k];
            s = ((f[q] + static_cast<float>(q) * q) - (f[p] + static_cast<float>(p) * p)) / (2.0f * (q - p));
            if (s <= z[k] && k > 0) {
                --k;
                continue;
            }
            break;
        }
        if (s <= z[k]) {  // k == 0 and q's parabola is below everywhere
            v[0] = q, z[0] = -kInf, z[1] = kInf;
            continue;
        }
        ++k;
        v[k] = q, z[k] = s, z[k + 1] = kInf;
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
        while (z[k + 1] < q) ++k;
        const float dq = static_cast<float>(q - v[k]);
        d[q] = dq * dq + f[v[k]];
    }
}

}  // namespace

bool traversable(const AttributedGrid& grid, int col, int row) {
    if (!grid.contains(col, row)) return false;
    const GridCell& cell = grid.at(col, row);
    return cell.is_ground && !cell.is_blocked;
}

std::vector<float> clearance_field(const AttributedGrid& grid) {
    const int cols = grid.cols(), rows = grid.rows();
    std::vector<float> sq(static_cast<std::size_t>(cols) * rows, kFar);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            if (!grid.explored(c, r) || grid.has_low_obstacle(c, r)) sq[static_cast<std::size_t>(r) * cols + c] = 0.0f;
        }
    }
    const int n = std::max(cols, rows);
    std::vector<float> f(n), d(n), z(n + 1);
    std::vector<int> v(n);
    for (int c = 0; c < cols; ++c) {  // columns, then rows
        f.resize(rows), d.resize(rows);
        for (int r = 0; r < rows; ++r) f[r] = sq[static_cast<std::size_t>(r) * cols + c];
        distance_transform_1d(f, d, v, z);
        for (int r = 0; r < rows; ++r) sq[static_cast<std::size_t>(r) * cols + c] = d[r];
    }
    for (int r = 0; r < rows; ++r) {
        f.resize(cols), d.resize(cols);
        for (int c = 0; c < cols; ++c) f[c] = sq[static_cast<std::size_t>(r) * cols + c];
        distance_transform_1d(f, d, v, z);
        for (int c = 0; c < cols; ++c) sq[static_cast<std::size_t>(r) * cols + c] = d[c];
    }
    const float cell = static_cast<float>(grid.config().cell_m);
    for (float& x : sq) x = x >= 0.5f * kFar ? kInf : std::sqrt(x) * cell;
    return sq;
}

PathPlanner::PathPlanner(const AttributedGrid& grid, PathParams params, std::vector<std::uint8_t> forbidden)
    : grid_(grid), params_(params), forbidden_(std::move(forbidden)), clearance_(clearance_field(grid)) {
    if (!forbidden_.empty() && forbidden_.size() != clearance_.size()) {
        throw std::invalid_argument("PathPlanner: the forbidden mask must have one entry per cell");
    }
    const float radius = static_cast<float>(grid.config().robot_radius_m);
    const float preferred = static_cast<float>(std::max(params.preferred_clearance_m, grid.config().robot_radius_m + 1e-3));
    step_factor_.resize(clearance_.size());
    for (std::size_t i = 0; i < clearance_.size(); ++i) {
        const float t = std::clamp((preferred - clearance_[i]) / (preferred - radius), 0.0f, 1.0f);
        step_factor_[i] = 1.0f + static_cast<float>(params.clearance_penalty) * t;
    }
    const int cols = grid.cols(), rows = grid.rows();
    const float safe = radius + static_cast<float>(params.safety_margin_m);
    const float tolerance = 0.05f * static_cast<float>(grid.config().cell_m);
    const auto clearance = [&](int c, int r) {
        return grid.contains(c, r) ? clearance_[static_cast<std::size_t>(r) * cols + c] : 0.0f;
    };
    passable_.assign(clearance_.size(), 0);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const std::size_t i = static_cast<std::size_t>(r) * cols + c;
            if (!traversable(grid, c, r) || (!forbidden_.empty() && forbidden_[i])) continue;
            const float here = clearance_[i] + tolerance;
            bool ok = clearance_[i] >= safe;
            // On a ridge: across some direction neither neighbour is higher and one is lower (a
            // ridge two cells wide has one equal neighbour; along a wall both are equal).
            constexpr int kAcross[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
            for (int k = 0; !ok && k < 4; ++k) {
                const float a = clearance(c + kAcross[k][0], r + kAcross[k][1]);
                const float b = clearance(c - kAcross[k][0], r - kAcross[k][1]);
                ok = a <= here && b <= here && std::min(a, b) < clearance_[i] - 2.0f * tolerance;
            }
            passable_[i] = ok;
        }
    }
}

bool PathPlanner::passable(int col, int row) const {
    return grid_.contains(col, row) && passable_[index(col, row)];
}

void PathPlanner::search(const Eigen::Vector2i& start, int goal_index, std::vector<float>& g,
                         std::vector<std::int32_t>& parent) const {
    const int cols = grid_.cols();
    const float cell = static_cast<float>(grid_.config().cell_m);
    const float diagonal = cell * std::sqrt(2.0f);
    g.assign(static_cast<std::size_t>(cols) * grid_.rows(), kInf);
    parent.assign(g.size(), -1);
    const auto heuristic = [&](int i) {  // octile distance: admissible, factors are >= 1
        if (goal_index < 0) return 0.0f;
        const int dx = std::abs(i % cols - goal_index % cols), dy = std::abs(i / cols - goal_index / cols);
        return cell * static_cast<float>(std::max(dx, dy) - std::min(dx, dy)) +
               diagonal * static_cast<float>(std::min(dx, dy));
    };
    // The robot may leave where it stands through ground cells near it that count as blocked
    // only by the grid's discretisation (it stands there, so its footprint is free).
    const double escape_cells = 0.5 * grid_.config().robot_radius_m / grid_.config().cell_m;
    const auto enterable = [&](int c, int r) {
        if (passable(c, r)) return true;
        if (!grid_.contains(c, r) || !grid_.at(c, r).is_ground) return false;
        if (!forbidden_.empty() && forbidden_[index(c, r)]) return false;
        const double dc = c - start.x(), dr = r - start.y();
        return dc * dc + dr * dr <= escape_cells * escape_cells;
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
            if (!enterable(nc, nr)) continue;
            // No corner cutting: a diagonal step needs both of its orthogonal neighbours.
            if (k >= 4 && (!enterable(nc, r) || !enterable(c, nr))) continue;
            const int j = nr * cols + nc;
            const float cost = g[i] + (k < 4 ? cell : diagonal) * step_factor_[j];
            if (cost < g[j]) {
                g[j] = cost, parent[j] = i;
                open.push({cost + heuristic(j), static_cast<std::uint32_t>(j)});
            }
        }
    }
}

GridPath PathPlanner::plan(const Eigen::Vector2i& start, const Eigen::Vector2i& goal) const {
    GridPath path;
    if (!grid_.contains(start.x(), start.y())) {
        path.failure = "the start is outside the grid";
        return path;
    }
    if (!grid_.contains(goal.x(), goal.y())) {
        path.failure = "the goal is outside the grid";
        return path;
    }
    if (!traversable(grid_, goal.x(), goal.y())) {
        const GridCell& cell = grid_.at(goal.x(), goal.y());
        path.failure = !cell.is_explored() ? "the goal is unexplored"
                       : cell.is_wall   ? "the goal is a wall"
                       : !cell.is_ground ? "the goal holds a low obstacle"
                                         : "the goal is within the robot's radius of an obstacle";
        return path;
    }
    if (!passable(goal.x(), goal.y())) {
        path.failure = "the goal lies outside the allowed region";
        return path;
    }
    std::vector<float> g;
    std::vector<std::int32_t> parent;
    const int goal_index = goal.y() * grid_.cols() + goal.x();
    search(start, goal_index, g, parent);
    if (!std::isfinite(g[goal_index])) {
        path.failure = "no path: the goal is not connected to the start through free ground";
        return path;
    }
    for (int i = goal_index; i >= 0; i = parent[i]) path.cells.emplace_back(i % grid_.cols(), i / grid_.cols());
    std::reverse(path.cells.begin(), path.cells.end());
    const double cell = grid_.config().cell_m;
    for (std::size_t k = 1; k < path.cells.size(); ++k) {
        path.length_m += cell * (path.cells[k] - path.cells[k - 1]).cast<double>().norm();
    }
    path.cost = g[goal_index];
    path.found = true;
    return path;
}

std::vector<float> PathPlanner::costs_from(const Eigen::Vector2i& start) const {
    if (!grid_.contains(start.x(), start.y())) {
        return std::vector<float>(static_cast<std::size_t>(grid_.cols()) * grid_.rows(), kInf);
    }
    std::vector<float> g;
    std::vector<std::int32_t> parent;
    search(start, -1, g, parent);
    return g;
}

bool PathPlanner::segment_passable(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                   float clearance) const {
    const double step = 0.25 * grid_.config().cell_m;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int k = 0; k <= n; ++k) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
        const auto c = grid_.cell_of(p);
        if (!c || !passable(c->x(), c->y()) || interpolated_clearance_m(p) < clearance) return false;
    }
    return true;
}

float PathPlanner::interpolated_clearance_m(const Eigen::Vector2d& xy) const {
    // Bilinear between the four cell centres around xy: a segment that leaves a door's ridge
    // by 2 cm loses 2 cm of clearance, which the nearest cell's value would not show (a cell is
    // 5 cm, the spare in a 0.88 m door 4 cm).
    const Eigen::Vector2d f = (xy - grid_.origin()) / grid_.config().cell_m - Eigen::Vector2d::Constant(0.5);
    const int c0 = static_cast<int>(std::floor(f.x())), r0 = static_cast<int>(std::floor(f.y()));
    const double u = f.x() - c0, v = f.y() - r0;
    const auto at = [&](int c, int r) {
        c = std::clamp(c, 0, grid_.cols() - 1), r = std::clamp(r, 0, grid_.rows() - 1);
        return std::min(static_cast<double>(clearance_m(c, r)), 1e3);  // no inf * 0
    };
    return static_cast<float>((1 - u) * (1 - v) * at(c0, r0) + u * (1 - v) * at(c0 + 1, r0) +
                              (1 - u) * v * at(c0, r0 + 1) + u * v * at(c0 + 1, r0 + 1));
}

std::vector<Eigen::Vector2d> PathPlanner::waypoints(const GridPath& path) const {
    std::vector<Eigen::Vector2d> out;
    if (path.cells.empty()) return out;
    const auto centre = [&](std::size_t k) { return grid_.cell_center(path.cells[k].x(), path.cells[k].y()); };
    const float preferred = static_cast<float>(params_.preferred_clearance_m);
    out.push_back(centre(0));
    std::size_t from = 0;
    const auto cell_passable = [&](std::size_t k) { return passable(path.cells[k].x(), path.cells[k].y()); };
    if (!cell_passable(0)) {
        // Out of a start that is not passable (the robot stands nearer an obstacle than its
        // radius and margin by the grid, as after a bump) cell by cell up to the first passable
        // one: the drive starts at the robot itself, and a straight line from there to a cell
        // beyond would graze what it stands near.
        while (from + 1 < path.cells.size()) {
            out.push_back(centre(++from));
            if (cell_passable(from)) break;
        }
    }
    while (from + 1 < path.cells.size()) {
        // The farthest cell reachable in a straight line that keeps the clearance the path had
        // (capped at the preferred one, a cell's width of slack for the discretisation).
        std::size_t best = from + 1;
        float path_min = kInf;
        for (std::size_t to = from + 1; to < path.cells.size(); ++to) {
            path_min = std::min(path_min, clearance_m(path.cells[to].x(), path.cells[to].y()));
            // Less a centimetre: between ridge cells the interpolated ridge sags a little.
            const float need = std::min(path_min, preferred) - static_cast<float>(kRidgeSag_m);
            // The first segment leaves the robot's own cell, which need not be passable.
            const Eigen::Vector2d a = from == 0 ? centre(std::min<std::size_t>(1, to)) : centre(from);
            if (segment_passable(a, centre(to), need)) best = to;
        }
        out.push_back(centre(best));
        from = best;
    }
    return out;
}

GridPath plan_path(const AttributedGrid& grid, const Eigen::Vector2i& start, const Eigen::Vector2i& goal) {
    return PathPlanner(grid).plan(start, goal);
}

std::vector<float> path_lengths_from(const AttributedGrid& grid, const Eigen::Vector2i& start) {
    return PathPlanner(grid).costs_from(start);
}

}  // namespace nbv
