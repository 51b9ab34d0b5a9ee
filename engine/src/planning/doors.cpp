#include "nbv/engine/planning/doors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "nbv/engine/math/median.hpp"

namespace nbv {
namespace {

// Wall directions tried through each lintel cell: every 15 deg over a half turn (a door's width
// read 3.5% long at worst); index 0 runs along x, kDirections / 2 along y.
constexpr int kDirections = 12;

// Distance from the centre of (c, r) along `dir` to where the first wall cell begins, crossing
// only explored cells without a low obstacle, in steps of half a cell (along an axis: k - 0.5
// cells to the k-th cell); -1 when no wall lies within `max_m`.
double distance_to_wall(const AttributedGrid& grid, int c, int r, const Eigen::Vector2d& dir, double max_m) {
    const double cell = grid.config().cell_m;
    const Eigen::Vector2d from = grid.cell_center(c, r);
    for (double t = 0.5 * cell; t <= max_m + 1e-9; t += 0.5 * cell) {
        const auto at = grid.cell_of(from + t * dir);
        if (!at) return -1;
        if (*at == Eigen::Vector2i(c, r)) continue;
        const GridCell& g = grid.at(at->x(), at->y());
        if (g.is_wall) return t;
        if (grid.has_low_obstacle(at->x(), at->y()) || !g.is_explored()) return -1;
    }
    return -1;
}

// The narrowest width between walls through lintel cell (c, r) within the bounds, and the index
// of the walls' direction; nullopt where walls do not close it on both sides within them.
std::optional<std::pair<double, int>> narrowest_walls(const AttributedGrid& grid, int c, int r, const DoorParams& params) {
    std::optional<std::pair<double, int>> best;
    for (int k = 0; k < kDirections; ++k) {
        const double a = M_PI * k / kDirections;
        const Eigen::Vector2d dir(std::cos(a), std::sin(a));
        const double plus = distance_to_wall(grid, c, r, dir, params.max_width_m);
        if (plus < 0) continue;
        const double minus = distance_to_wall(grid, c, r, -dir, params.max_width_m);
        if (minus < 0) continue;
        const double w = plus + minus;  // the free span between the walls
        if (w < params.min_width_m - 1e-9 || w > params.max_width_m + 1e-9) continue;
        if (!best || w < best->first - 1e-9) best = std::pair{w, k};
    }
    return best;
}

bool similar_directions(int a, int b) {
    const int d = std::abs(a - b);
    return std::min(d, kDirections - d) <= 1;
}

}  // namespace

std::vector<Door> find_doors(const AttributedGrid& grid, const DoorParams& params) {
    if (!(params.min_width_m > 0) || !(params.max_width_m > params.min_width_m) || params.min_cells < 1) {
        throw std::invalid_argument("doors: need 0 < min_width_m < max_width_m and min_cells >= 1");
    }
    const double cell = grid.config().cell_m;
    const int cols = grid.cols(), rows = grid.rows();
    // Per lintel cell: the width between the walls and their direction's index (-1: none).
    std::vector<float> width(static_cast<std::size_t>(cols) * rows, 0.0f);
    std::vector<std::int8_t> axis(width.size(), -1);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            if (!grid.at(c, r).is_ground || !grid.has_high_obstacle(c, r)) continue;
            if (const auto walls = narrowest_walls(grid, c, r, params)) {
                const std::size_t i = static_cast<std::size_t>(r) * cols + c;
                width[i] = static_cast<float>(walls->first);
                axis[i] = static_cast<std::int8_t>(walls->second);
            }
        }
    }
    // Connected lintel cells of similar wall directions form one door.
    std::vector<Door> doors;
    std::vector<std::uint8_t> seen(width.size(), 0);
    for (std::size_t start = 0; start < width.size(); ++start) {
        if (axis[start] < 0 || seen[start]) continue;
        std::vector<std::size_t> stack = {start}, members;
        seen[start] = 1;
        while (!stack.empty()) {
            const std::size_t i = stack.back();
            stack.pop_back();
            members.push_back(i);
            const int c = static_cast<int>(i % cols), r = static_cast<int>(i / cols);
            // 8-connected: a thin lintel in a turned wall is a staircase of cells.
            for (const auto& [dc, dr] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}}) {
                if (!grid.contains(c + dc, r + dr)) continue;
                const std::size_t j = static_cast<std::size_t>(r + dr) * cols + (c + dc);
                if (axis[j] >= 0 && similar_directions(axis[j], axis[i]) && !seen[j]) seen[j] = 1, stack.push_back(j);
            }
        }
        if (static_cast<int>(members.size()) < params.min_cells) continue;
        Door d;
        std::vector<float> widths;
        std::array<int, kDirections> votes{};
        for (std::size_t i : members) {
            d.center += grid.cell_center(static_cast<int>(i % cols), static_cast<int>(i / cols));
            widths.push_back(width[i]);
            ++votes[static_cast<std::size_t>(axis[i])];
        }
        d.center /= static_cast<double>(members.size());
        d.width_m = upper_median(std::move(widths));
        // The passage runs across the walls' direction (the members' most common one).
        const int walls = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
        d.crossing_yaw_rad = M_PI * walls / kDirections + M_PI / 2;
        if (d.crossing_yaw_rad > M_PI - 1e-9) d.crossing_yaw_rad -= M_PI;  // in [0, pi)
        // A door leads somewhere: on both sides, the way through holds no low obstacle (ground or
        // not yet seen), unlike a gap between furniture under a shelf.
        const Eigen::Vector2d through(std::cos(d.crossing_yaw_rad), std::sin(d.crossing_yaw_rad));
        bool open = true;
        for (double side : {-1.0, 1.0}) {
            for (double s = 2 * cell; s <= params.clear_depth_m + 1e-9 && open; s += cell) {
                const auto c = grid.cell_of(d.center + side * s * through);
                open = !c || !grid.has_low_obstacle(c->x(), c->y());
            }
        }
        if (open) doors.push_back(d);
    }
    return doors;
}

int DoorSet::merge(const std::vector<Door>& found) {
    int added = 0;
    for (const Door& d : found) {
        const auto known = std::find_if(doors_.begin(), doors_.end(), [&](const Door& k) {
            return (k.center - d.center).norm() < std::max(k.width_m, d.width_m);
        });
        if (known == doors_.end()) {
            doors_.push_back(d);
            ++added;
            continue;
        }
        // The grid has grown since: a door first seen from afar (part of a wall not yet seen
        // low, which reads as more door) takes the newer geometry. It stays used or refused if it was.
        const bool used = known->used, refused = known->refused;
        *known = d;
        known->used = used;
        known->refused = refused;
    }
    return added;
}

int DoorSet::nearest_unused(const Eigen::Vector2d& from) const {
    int best = -1;
    double best_d = 0;
    for (std::size_t i = 0; i < doors_.size(); ++i) {
        if (doors_[i].used || doors_[i].refused) continue;
        const double d = (doors_[i].center - from).norm();
        if (best < 0 || d < best_d) best = static_cast<int>(i), best_d = d;
    }
    return best;
}

namespace {

/// A mask with one entry per grid cell, row-major, set on the cells within the square of
/// half-side reach(door) about each door's centre where inside(door, offset from the centre)
/// holds; a door whose square leaves the grid is left out.
template <class Reach, class Inside>
std::vector<std::uint8_t> door_mask(const AttributedGrid& grid, const std::vector<Door>& doors, Reach reach,
                                    Inside inside) {
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(grid.cols()) * grid.rows(), 0);
    for (const Door& d : doors) {
        const double r = reach(d);
        const auto lo = grid.cell_of(d.center - Eigen::Vector2d(r, r));
        const auto hi = grid.cell_of(d.center + Eigen::Vector2d(r, r));
        if (!lo || !hi) continue;
        for (int row = lo->y(); row <= hi->y(); ++row) {
            for (int col = lo->x(); col <= hi->x(); ++col) {
                if (inside(d, grid.cell_center(col, row) - d.center)) {
                    mask[static_cast<std::size_t>(row) * grid.cols() + col] = 1;
                }
            }
        }
    }
    return mask;
}

}  // namespace

std::vector<std::uint8_t> door_discs(const AttributedGrid& grid, const std::vector<Door>& doors, double margin_m) {
    const auto radius = [margin_m](const Door& d) { return 0.5 * d.width_m + margin_m; };
    return door_mask(grid, doors, radius, [&](const Door& d, const Eigen::Vector2d& offset) {
        return offset.norm() <= radius(d);
    });
}

std::vector<std::uint8_t> door_openings(const AttributedGrid& grid, const std::vector<Door>& doors) {
    const double cell_m = grid.config().cell_m;
    // Thick enough that no traced beam (a digital line) slips through between its cells.
    const double half_depth_m = 2.0 * cell_m;
    const auto half_width = [cell_m](const Door& d) { return 0.5 * d.width_m + cell_m; };
    return door_mask(grid, doors, [&](const Door& d) { return half_width(d) + half_depth_m; },
                     [&](const Door& d, const Eigen::Vector2d& offset) {
                         const Eigen::Vector2d axis(std::cos(d.crossing_yaw_rad), std::sin(d.crossing_yaw_rad));
                         const Eigen::Vector2d across(-axis.y(), axis.x());
                         return std::abs(offset.dot(axis)) <= half_depth_m && std::abs(offset.dot(across)) <= half_width(d);
                     });
}

}  // namespace nbv
