#include "nbv/engine/planning/attributed_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nbv {
namespace {

constexpr double kGrowMargin_m = 4.0;  // grow by more than needed: fewer copies

// Inserts h into the ascending list of the lowest heights, dropping the highest.
void keep_lowest(std::array<float, GridCell::kLowestHigh>& lowest, float h) {
    if (!(h < lowest.back())) return;
    int k = GridCell::kLowestHigh - 1;
    for (; k > 0 && lowest[k - 1] > h; --k) lowest[k] = lowest[k - 1];
    lowest[k] = h;
}

// A running maximum over windows of 2 * half + 1 values along one line of `n` values starting at
// `in` with stride `stride` (out of range counts as -inf). Windows are short (ceiling_reach_m /
// cell_m, about 10): the direct way.
void window_max(const float* in, float* out, int n, int stride, int half) {
    for (int i = 0; i < n; ++i) {
        float m = -kNoHeight;
        for (int j = std::max(0, i - half); j <= std::min(n - 1, i + half); ++j) m = std::max(m, in[j * stride]);
        out[i * stride] = m;
    }
}

}  // namespace

AttributedGrid::AttributedGrid(GridConfig config) : config_(config) {
    if (!(config_.cell_m > 0) || !(config_.platform_height_m > config_.low_obstacle_min_m) ||
        !(config_.ceiling_band_m >= 0) || !(config_.ceiling_reach_m >= 0) || config_.min_points < 1 ||
        config_.min_points > GridCell::kLowestHigh ||
        !(config_.robot_radius_m > 0) || !(config_.near_obstacle_margin_m >= 0) ||
        !(config_.driven_clear_margin_m >= 0)) {
        throw std::invalid_argument(
            "grid: need cell_m > 0, low_obstacle_min_m < platform_height_m, ceiling_band_m >= 0, "
            "ceiling_reach_m >= 0, 1 <= min_points <= 4, robot_radius_m > 0, near_obstacle_margin_m >= 0 and "
            "driven_clear_margin_m >= 0");
    }
}

void AttributedGrid::clear() {
    cols_ = rows_ = 0;
    cells_.clear();
    origin_.setZero();
}

std::optional<Eigen::Vector2i> AttributedGrid::cell_of(const Eigen::Vector2d& xy) const {
    const Eigen::Vector2d f = (xy - origin_) / config_.cell_m;
    const Eigen::Vector2i c(static_cast<int>(std::floor(f.x())), static_cast<int>(std::floor(f.y())));
    if (!contains(c.x(), c.y())) return std::nullopt;
    return c;
}

Eigen::Vector2d AttributedGrid::cell_center(int col, int row) const {
    return origin_ + (Eigen::Vector2d(col, row) + Eigen::Vector2d::Constant(0.5)) * config_.cell_m;
}

bool AttributedGrid::low_obstacle(const GridCell& cell) const {
    // Well inside where the robot stood nothing low was (points there are its own body or
    // noise), unless the base itself met something there.
    return cell.bumped || (!cell.driven_clear && cell.low_points >= config_.min_points);
}

bool AttributedGrid::has_low_obstacle(int col, int row) const {
    return contains(col, row) && low_obstacle(at(col, row));
}

bool AttributedGrid::has_high_obstacle(int col, int row) const {
    return contains(col, row) && at(col, row).has_high_obstacle;
}

void AttributedGrid::grow_to_cover(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy) {
    const double c = config_.cell_m;
    const Eigen::Vector2d have_min = origin_;
    const Eigen::Vector2d have_max = origin_ + Eigen::Vector2d(cols_, rows_) * c;
    if (cols_ > 0 && (min_xy.array() >= have_min.array()).all() &&
        (max_xy.array() < have_max.array()).all()) {
        return;
    }
    // The new extent on whole cells of the old lattice, so that cells keep their places.
    Eigen::Vector2d new_min = cols_ > 0 ? have_min : min_xy;
    Eigen::Vector2d new_max = cols_ > 0 ? have_max : max_xy;
    for (int k = 0; k < 2; ++k) {
        if (min_xy[k] < new_min[k]) {
            new_min[k] -= std::ceil((new_min[k] - min_xy[k] + kGrowMargin_m) / c) * c;
        }
        if (max_xy[k] >= new_max[k]) new_max[k] = max_xy[k] + kGrowMargin_m;
    }
    if (cols_ == 0) {
        new_min = (new_min / c).array().floor() * c;
        new_min.array() -= kGrowMargin_m;
    }
    const int new_cols = static_cast<int>(std::ceil((new_max.x() - new_min.x()) / c)) + 1;
    const int new_rows = static_cast<int>(std::ceil((new_max.y() - new_min.y()) / c)) + 1;
    const int shift_c = static_cast<int>(std::lround((origin_.x() - new_min.x()) / c));
    const int shift_r = static_cast<int>(std::lround((origin_.y() - new_min.y()) / c));
    std::vector<GridCell> cells(static_cast<std::size_t>(new_cols) * new_rows);
    for (int r = 0; r < rows_; ++r) {
        std::copy_n(&cells_[static_cast<std::size_t>(r) * cols_], cols_,
                    &cells[static_cast<std::size_t>(r + shift_r) * new_cols + shift_c]);
    }
    cells_ = std::move(cells);
    origin_ = cols_ > 0 ? origin_ - Eigen::Vector2d(shift_c, shift_r) * c : new_min;
    cols_ = new_cols, rows_ = new_rows;
}

void AttributedGrid::add_points(const std::vector<Eigen::Vector3f>& points) {
    if (points.empty()) return;
    Eigen::Vector2d lo = points[0].head<2>().cast<double>(), hi = lo;
    for (const auto& p : points) {
        lo = lo.cwiseMin(p.head<2>().cast<double>());
        hi = hi.cwiseMax(p.head<2>().cast<double>());
    }
    grow_to_cover(lo, hi);
    const double inv = 1.0 / config_.cell_m;
    for (const auto& p : points) {
        const int col = static_cast<int>(std::floor((p.x() - origin_.x()) * inv));
        const int row = static_cast<int>(std::floor((p.y() - origin_.y()) * inv));
        GridCell& cell = cells_[static_cast<std::size_t>(row) * cols_ + col];
        const float h = static_cast<float>(p.z() - config_.floor_z_m);
        if (cell.points == 0) {
            cell.min_height_m = cell.max_height_m = h;
        } else {
            cell.min_height_m = std::min(cell.min_height_m, h);
            cell.max_height_m = std::max(cell.max_height_m, h);
        }
        if (cell.points < UINT16_MAX) ++cell.points;
        if (h >= config_.low_obstacle_min_m && h <= config_.platform_height_m) {
            if (cell.low_points < UINT16_MAX) ++cell.low_points;
        } else if (h > config_.platform_height_m) {
            if (cell.high_points < UINT16_MAX) ++cell.high_points;
            keep_lowest(cell.lowest_high_m, h);
        }
    }
}

void AttributedGrid::add_points(const std::vector<Eigen::Vector3f>& points_scan,
                                const Eigen::Isometry3d& T_map_scan) {
    const Eigen::Isometry3f T = T_map_scan.cast<float>();
    std::vector<Eigen::Vector3f> moved;
    moved.reserve(points_scan.size());
    for (const auto& p : points_scan) moved.push_back(T * p);
    add_points(moved);
}

void AttributedGrid::add_image(const std::vector<Eigen::Vector3f>& points_scan, const Eigen::Isometry3d& T_map_scan) {
    const Eigen::Isometry3f T = T_map_scan.cast<float>();
    std::vector<Eigen::Vector3f> moved;
    moved.reserve(points_scan.size());
    for (const auto& p : points_scan) moved.push_back(T * p);
    add_points(moved);
    const Eigen::Vector3f origin = T.translation();
    const float floor = static_cast<float>(config_.floor_z_m);
    const float low = static_cast<float>(config_.low_obstacle_min_m);
    const float h0 = origin.z() - floor;
    if (h0 <= low) return;
    const float step = static_cast<float>(0.5 * config_.cell_m);
    const double inv = 1.0 / config_.cell_m;
    for (const auto& p : moved) {
        const float h = p.z() - floor;
        if (h >= low || h < -low) continue;  // not a floor point
        // The beam origin -> p runs below `low` from t0 on.
        const float t0 = (h0 - low) / (h0 - h);
        const Eigen::Vector2f a = origin.head<2>() + t0 * (p.head<2>() - origin.head<2>());
        const Eigen::Vector2f b = p.head<2>();
        const float length = (b - a).norm();
        const int n = static_cast<int>(length / step);
        for (int k = 0; k <= n; ++k) {
            const Eigen::Vector2f q = a + (b - a) * (n > 0 ? static_cast<float>(k) / n : 1.0f);
            const int col = static_cast<int>(std::floor((q.x() - origin_.x()) * inv));
            const int row = static_cast<int>(std::floor((q.y() - origin_.y()) * inv));
            if (contains(col, row)) cells_[static_cast<std::size_t>(row) * cols_ + col].seen_free = true;
        }
    }
}

void AttributedGrid::mark_driven(const Eigen::Vector2d& xy, double radius_m) {
    const Eigen::Vector2d r(radius_m, radius_m);
    grow_to_cover(xy - r, xy + r);
    const auto lo = cell_of(xy - r), hi = cell_of(xy + r);
    if (!lo || !hi) return;
    for (int row = lo->y(); row <= hi->y(); ++row) {
        for (int col = lo->x(); col <= hi->x(); ++col) {
            const double d = (cell_center(col, row) - xy).norm();
            if (d > radius_m) continue;
            GridCell& cell = cells_[static_cast<std::size_t>(row) * cols_ + col];
            cell.driven = true;
            cell.driven_clear |= d <= radius_m - config_.driven_clear_margin_m;
        }
    }
}

void AttributedGrid::mark_bump(const Eigen::Vector2d& xy) {
    grow_to_cover(xy, xy);
    if (const auto c = cell_of(xy)) cells_[static_cast<std::size_t>(c->y()) * cols_ + c->x()].bumped = true;
}

void AttributedGrid::mark_driven_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius_m) {
    const int n = static_cast<int>(std::ceil((b - a).norm() / (0.5 * config_.cell_m)));
    for (int k = 0; k <= n; ++k) mark_driven(a + (b - a) * (n > 0 ? static_cast<double>(k) / n : 0.0), radius_m);
}

std::vector<float> AttributedGrid::local_ceiling() const {
    std::vector<float> top(cells_.size(), -kNoHeight), rows_max(cells_.size());
    for (std::size_t i = 0; i < cells_.size(); ++i) {
        if (cells_[i].points >= config_.min_points) top[i] = cells_[i].max_height_m;
    }
    const int half = static_cast<int>(std::floor(config_.ceiling_reach_m / config_.cell_m + 1e-9));
    for (int r = 0; r < rows_; ++r) {
        const std::size_t o = static_cast<std::size_t>(r) * cols_;
        window_max(&top[o], &rows_max[o], cols_, 1, half);
    }
    for (int c = 0; c < cols_; ++c) window_max(&rows_max[c], &top[c], rows_, cols_, half);
    return top;
}

void AttributedGrid::update_indirect() {
    const std::vector<float> ceiling = local_ceiling();
    const float band = static_cast<float>(config_.ceiling_band_m);
    for (int r = 0; r < rows_; ++r) {
        for (int c = 0; c < cols_; ++c) {
            const std::size_t i = static_cast<std::size_t>(r) * cols_ + c;
            GridCell& cell = cells_[i];
            const bool low = low_obstacle(cell);
            // The min_points-th lowest point above the platform lies below the ceiling's band.
            const bool high = cell.lowest_high_m[config_.min_points - 1] < ceiling[i] - band;
            cell.has_high_obstacle = high;
            cell.is_wall = low && high;
            cell.is_ground = cell.is_explored() && !low;
            cell.is_near_obstacle = false;
            cell.is_blocked = false;
        }
    }
    // Stamp a disc of the radius plus margin around every low obstacle.
    const double reach = config_.robot_radius_m + config_.near_obstacle_margin_m;
    const int k = static_cast<int>(std::ceil(reach / config_.cell_m));
    const double reach_cells_sq = (reach / config_.cell_m) * (reach / config_.cell_m);
    const double radius_cells = config_.robot_radius_m / config_.cell_m;
    struct Offset {
        int dc, dr;
        bool blocks;  ///< within the radius itself
    };
    std::vector<Offset> disc;
    for (int dr = -k; dr <= k; ++dr) {
        for (int dc = -k; dc <= k; ++dc) {
            const double d_sq = dr * dr + dc * dc;
            if (d_sq <= reach_cells_sq) disc.push_back({dc, dr, d_sq < radius_cells * radius_cells});
        }
    }
    for (int r = 0; r < rows_; ++r) {
        for (int c = 0; c < cols_; ++c) {
            if (!has_low_obstacle(c, r)) continue;
            for (const Offset& o : disc) {
                const int cc = c + o.dc, rr = r + o.dr;
                if (!contains(cc, rr)) continue;
                GridCell& near = cells_[static_cast<std::size_t>(rr) * cols_ + cc];
                if (!near.is_ground) continue;
                near.is_near_obstacle = true;
                near.is_blocked |= o.blocks;
            }
        }
    }
}

}  // namespace nbv
