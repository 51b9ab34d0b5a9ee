#include "nbv/engine/exploration/frontier_planner.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>

namespace nbv {

int label_frontiers(const AttributedGrid& grid, int min_cells, std::vector<int>& labels,
                    const std::vector<std::uint8_t>& excluded) {
    const int cols = grid.cols(), rows = grid.rows();
    const auto is_frontier = [&](int c, int r) {
        if (!grid.contains(c, r) || grid.explored(c, r)) return false;
        if (!excluded.empty() && excluded[static_cast<std::size_t>(r) * cols + c]) return false;
        constexpr int k4[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& d : k4) {
            const int nc = c + d[0], nr = r + d[1];
            if (grid.contains(nc, nr) && grid.at(nc, nr).is_ground) return true;
        }
        return false;
    };
    labels.assign(static_cast<std::size_t>(cols) * rows, -1);
    std::vector<std::uint8_t> seen(labels.size(), 0);
    int count = 0;
    std::vector<int> members;
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const std::size_t i = static_cast<std::size_t>(r) * cols + c;
            if (seen[i] || !is_frontier(c, r)) continue;
            members.clear();
            std::deque<int> queue{static_cast<int>(i)};
            seen[i] = 1;
            while (!queue.empty()) {
                const int j = queue.front();
                queue.pop_front();
                members.push_back(j);
                for (int dr = -1; dr <= 1; ++dr) {
                    for (int dc = -1; dc <= 1; ++dc) {
                        const int nc = j % cols + dc, nr = j / cols + dr;
                        if (!grid.contains(nc, nr)) continue;
                        const std::size_t k = static_cast<std::size_t>(nr) * cols + nc;
                        if (seen[k] || !is_frontier(nc, nr)) continue;
                        seen[k] = 1;
                        queue.push_back(static_cast<int>(k));
                    }
                }
            }
            if (static_cast<int>(members.size()) < min_cells) continue;
            for (int j : members) labels[j] = count;
            ++count;
        }
    }
    return count;
}

std::vector<int> grid_wave(const AttributedGrid& grid, int reach, std::deque<int> queue, std::vector<int>* carry) {
    const int cols = grid.cols();
    std::vector<int> steps(static_cast<std::size_t>(cols) * grid.rows(), std::numeric_limits<int>::max());
    for (const int i : queue) steps[static_cast<std::size_t>(i)] = 0;
    while (!queue.empty()) {
        const int j = queue.front();
        queue.pop_front();
        if (steps[j] >= reach) continue;
        for (int dr = -1; dr <= 1; ++dr) {
            for (int dc = -1; dc <= 1; ++dc) {
                const int nc = j % cols + dc, nr = j / cols + dr;
                if (!grid.contains(nc, nr)) continue;
                const std::size_t k = static_cast<std::size_t>(nr) * cols + nc;
                if (steps[k] <= steps[j] + 1) continue;
                steps[k] = steps[j] + 1;
                if (carry) (*carry)[k] = (*carry)[j];
                queue.push_back(static_cast<int>(k));
            }
        }
    }
    return steps;
}

FrontierPlanner::FrontierPlanner(FrontierParams params)
    : ExplorationPlanner(ExplorationMode::FastRoomScan, params.max_failures, params.blacklist_radius_m),
      params_(std::move(params)) {
    if (params_.ring_images < 1 || params_.min_frontier_cells < 1 || params_.goal_reach_m <= 0 ||
        params_.max_failures < 1) {
        throw std::invalid_argument(
            "FrontierParams: need ring_images >= 1, min_frontier_cells >= 1, goal_reach_m > 0, max_failures >= 1");
    }
}

Proposal FrontierPlanner::propose(const AttributedGrid& grid, const Pose2& robot) {
    Proposal p;
    p.goal = robot;
    const auto ring_at = [&](const Pose2& at) {
        for (int k = 0; k < params_.ring_images; ++k) {
            p.scan_yaws_rad.push_back(wrap_angle(at.yaw_rad + 2.0 * M_PI * k / params_.ring_images));
        }
    };
    if (goals_.empty() && mode_ == ExplorationMode::FastRoomScan) {
        p.kind = Proposal::Kind::Scan;
        p.mode = mode_;
        ring_at(robot);
        p.waypoints = {robot.translation()};
        p.reason = "a full set of images at the start";
        return p;
    }
    mode_ = ExplorationMode::ExploreFloor;
    const auto start = grid.cell_of(robot.translation());
    std::vector<int> labels;
    if (give_up_pending_ && !goals_.empty()) {
        // What is still frontier near the last goal was in view and stayed unknown.
        label_frontiers(grid, 1, labels);
        for (std::size_t i = 0; i < labels.size(); ++i) {
            if (labels[i] < 0) continue;
            const Eigen::Vector2d xy = grid.cell_center(static_cast<int>(i % grid.cols()), static_cast<int>(i / grid.cols()));
            if ((xy - goals_.back()).norm() <= params_.give_up_radius_m) given_up_.push_back(xy);
        }
        give_up_pending_ = false;
    }
    std::vector<std::uint8_t> excluded(static_cast<std::size_t>(grid.cols()) * grid.rows(), 0);
    for (const Eigen::Vector2d& xy : given_up_) {
        if (const auto c = grid.cell_of(xy)) excluded[static_cast<std::size_t>(c->y()) * grid.cols() + c->x()] = 1;
    }
    const int frontiers = label_frontiers(grid, params_.min_frontier_cells, labels, excluded);
    const PathPlanner planner(grid, params_.path);
    // Cells within goal_reach_m of a frontier: a breadth-first wave from all frontier cells.
    const int cols = grid.cols();
    const int reach = static_cast<int>(std::ceil(params_.goal_reach_m / grid.config().cell_m));
    std::vector<int> nearest_frontier(labels.size(), -1);
    std::deque<int> queue;
    for (std::size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] >= 0) nearest_frontier[i] = labels[i], queue.push_back(static_cast<int>(i));
    }
    grid_wave(grid, reach, queue, &nearest_frontier);
    std::size_t best = labels.size();
    float best_cost = std::numeric_limits<float>::infinity();
    if (start) {
        const std::vector<float> costs = planner.costs_from(*start);
        for (std::size_t i = 0; i < labels.size(); ++i) {
            if (nearest_frontier[i] < 0 || !std::isfinite(costs[i]) || costs[i] >= best_cost) continue;
            const int c = static_cast<int>(i % cols), r = static_cast<int>(i / cols);
            if (!planner.passable(c, r)) continue;
            const Eigen::Vector2d xy = grid.cell_center(c, r);
            const bool visited = std::any_of(goals_.begin(), goals_.end(), [&](const Eigen::Vector2d& g) {
                return (g - xy).norm() < params_.min_goal_separation_m;
            });
            if (visited || blacklisted(xy)) continue;
            best_cost = costs[i], best = i;
        }
    }
    if (best == labels.size()) {
        mode_ = ExplorationMode::Finished;
        p.kind = Proposal::Kind::Finish;
        p.mode = mode_;
        std::ostringstream out;
        out << "no reachable frontier (" << frontiers << " frontiers of at least "
            << params_.min_frontier_cells << " cells on the grid)";
        p.reason = out.str();
        return p;
    }
    const int col = static_cast<int>(best % cols), row = static_cast<int>(best / cols);
    const GridPath path = planner.plan(*start, {col, row});
    p.kind = Proposal::Kind::Scan;
    p.mode = mode_;
    p.waypoints = planner.waypoints(path);
    p.waypoints.front() = robot.translation();
    p.path_length_m = path.length_m;
    const Eigen::Vector2d xy = grid.cell_center(col, row);
    const Eigen::Vector2d last = p.waypoints.size() >= 2 ? p.waypoints[p.waypoints.size() - 2] : robot.translation();
    const double heading = (xy - last).norm() > 1e-6 ? std::atan2(xy.y() - last.y(), xy.x() - last.x()) : robot.yaw_rad;
    p.goal = {xy.x(), xy.y(), heading};
    ring_at(p.goal);
    std::ostringstream out;
    out << "nearest frontier (" << frontiers << " on the grid): path " << path.length_m << " m";
    p.reason = out.str();
    return p;
}

void FrontierPlanner::report(const Proposal& proposal, const Outcome& outcome) {
    if (proposal.kind != Proposal::Kind::Scan) return;
    const Eigen::Vector2d xy = proposal.goal.translation();
    if (outcome.completed) {
        goals_.push_back(outcome.pose.translation());
        give_up_pending_ = true;
        return;
    }
    goals_.push_back(xy);  // not proposed again (nearest frontiers would retry it forever)
    note_failure(xy, "the goal", outcome.failure);
}

PlannerCheckpoint FrontierPlanner::checkpoint() const {
    PlannerCheckpoint c = ExplorationPlanner::checkpoint();
    c.goals = goals_;
    c.given_up = given_up_;
    c.give_up_pending = give_up_pending_;
    return c;
}

void FrontierPlanner::restore(const PlannerCheckpoint& c) {
    ExplorationPlanner::restore(c);
    goals_ = c.goals;
    given_up_ = c.given_up;
    give_up_pending_ = c.give_up_pending;
}

}  // namespace nbv
