#include "nbv/engine/planning/doors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nbv {
namespace {

// Distance (cells) from (c, r) along (dc, dr) to the first wall cell, crossing only cells
// without a low obstacle; -1 when none within `max_cells`.
int cells_to_wall(const AttributedGrid& grid, int c, int r, int dc, int dr, int max_cells) {
    for (int k = 1; k <= max_cells; ++k) {
        const int cc = c + k * dc, rr = r + k * dr;
        if (!grid.contains(cc, rr)) return -1;
        if (grid.at(cc, rr).is_wall) return k;
        if (grid.has_low_obstacle(cc, rr) || !grid.at(cc, rr).is_explored()) return -1;
    }
    return -1;
}

}  // namespace

std::vector<Door> find_doors(const AttributedGrid& grid, const DoorParams& params) {
    if (!(params.min_width_m > 0) || !(params.max_width_m > params.min_width_m) || params.min_cells < 1) {
        throw std::invalid_argument("doors: need 0 < min_width_m < max_width_m and min_cells >= 1");
    }
    const double cell = grid.config().cell_m;
    const int max_cells = static_cast<int>(std::ceil(params.max_width_m / cell));
    const int cols = grid.cols(), rows = grid.rows();
    // Per lintel cell: the width between the walls and the axis they lie on (0: x, 1: y).
    std::vector<float> width(static_cast<std::size_t>(cols) * rows, 0.0f);
    std::vector<std::int8_t> axis(width.size(), -1);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const GridCell& g = grid.at(c, r);
            if (!g.is_ground || !grid.has_high_obstacle(c, r)) continue;
            for (int a = 0; a < 2; ++a) {
                const int dc = a == 0 ? 1 : 0, dr = a == 0 ? 0 : 1;
                const int plus = cells_to_wall(grid, c, r, dc, dr, max_cells);
                const int minus = cells_to_wall(grid, c, r, -dc, -dr, max_cells);
                if (plus < 0 || minus < 0) continue;
                const double w = (plus + minus - 1) * cell;  // free cells between the walls
                if (w < params.min_width_m || w > params.max_width_m) continue;
                const std::size_t i = static_cast<std::size_t>(r) * cols + c;
                if (axis[i] < 0 || w < width[i]) width[i] = static_cast<float>(w), axis[i] = static_cast<std::int8_t>(a);
            }
        }
    }
    // Connected lintel cells form one door.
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
            for (const auto& [dc, dr] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
                if (!grid.contains(c + dc, r + dr)) continue;
                const std::size_t j = static_cast<std::size_t>(r + dr) * cols + (c + dc);
                if (axis[j] == axis[start] && !seen[j]) seen[j] = 1, stack.push_back(j);
            }
        }
        if (static_cast<int>(members.size()) < params.min_cells) continue;
        Door d;
        std::vector<float> widths;
        for (std::size_t i : members) {
            d.center += grid.cell_center(static_cast<int>(i % cols), static_cast<int>(i / cols));
            widths.push_back(width[i]);
        }
        d.center /= static_cast<double>(members.size());
        std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
        d.width_m = widths[widths.size() / 2];
        // Walls along x: the passage runs along y, and the other way round.
        d.crossing_yaw_rad = axis[start] == 0 ? M_PI / 2 : 0.0;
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

}  // namespace nbv
