#include "nbv/drivers/sim/obstacle_map.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace nbv::drivers {
namespace {

constexpr double kExactWithin_m = 0.6;  // beyond, the cell-centred distance (within 1.5 cm)

using Polygon = std::vector<Eigen::Vector3f>;

// Sutherland-Hodgman against the half space sign * (z - z0) >= 0.
Polygon clip_z(const Polygon& in, float z0, float sign) {
    Polygon out;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const Eigen::Vector3f& a = in[i];
        const Eigen::Vector3f& b = in[(i + 1) % in.size()];
        const float da = sign * (a.z() - z0), db = sign * (b.z() - z0);
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
}

bool inside_convex(const Polygon& poly, const Eigen::Vector2f& p) {
    int sign = 0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const Eigen::Vector2f a = poly[i].head<2>(), b = poly[(i + 1) % poly.size()].head<2>();
        const float cross = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
        if (std::abs(cross) < 1e-9f) continue;
        const int s = cross > 0 ? 1 : -1;
        if (sign != 0 && s != sign) return false;
        sign = s;
    }
    return true;
}

}  // namespace

ObstacleMap::ObstacleMap(const WorldMesh& world, double height_m, const ObstacleMapParams& params)
    : cell_m_(params.cell_m) {
    const Eigen::AlignedBox3f box = world.bounds();
    origin_ = box.min().head<2>().cast<double>();
    const int cols = static_cast<int>(std::ceil(box.sizes().x() / cell_m_)) + 1;
    const int rows = static_cast<int>(std::ceil(box.sizes().y() / cell_m_)) + 1;
    occupied_ = cv::Mat::zeros(rows, cols, CV_8U);
    const float z_lo = world.floor_z() + static_cast<float>(params.step_height_m);
    const float z_hi = world.floor_z() + static_cast<float>(height_m);
    auto mark = [&](const Eigen::Vector2f& p) {
        const int c = static_cast<int>((p.x() - origin_.x()) / cell_m_);
        const int r = static_cast<int>((p.y() - origin_.y()) / cell_m_);
        if (r >= 0 && r < rows && c >= 0 && c < cols) occupied_.at<std::uint8_t>(r, c) = 255;
    };
    for (const auto& t : world.triangles) {
        Polygon poly = {world.vertices[t[0]], world.vertices[t[1]], world.vertices[t[2]]};
        poly = clip_z(clip_z(poly, z_lo, 1.0f), z_hi, -1.0f);
        if (poly.size() < 2) continue;
        // The outline, sampled finer than a cell (vertical walls project to a segment) ...
        for (std::size_t i = 0; i < poly.size(); ++i) {
            const Eigen::Vector2f a = poly[i].head<2>(), b = poly[(i + 1) % poly.size()].head<2>();
            const int steps = static_cast<int>((b - a).norm() / (0.5 * cell_m_)) + 1;
            for (int s = 0; s <= steps; ++s) mark(a + (b - a) * (static_cast<float>(s) / steps));
        }
        // ... and the inside of flat parts, by cell centres.
        Eigen::AlignedBox2f extent;
        for (const auto& p : poly) extent.extend(p.head<2>());
        for (double y = extent.min().y(); y <= extent.max().y(); y += cell_m_) {
            for (double x = extent.min().x(); x <= extent.max().x(); x += cell_m_) {
                const Eigen::Vector2f p(static_cast<float>(x), static_cast<float>(y));
                if (inside_convex(poly, p)) mark(p);
            }
        }
    }
    cv::Mat free_space;
    cv::bitwise_not(occupied_, free_space);
    cv::distanceTransform(free_space, clearance_cells_, cv::DIST_L2, cv::DIST_MASK_PRECISE);
}

bool ObstacleMap::inside(const Eigen::Vector2d& p) const {
    const double c = (p.x() - origin_.x()) / cell_m_, r = (p.y() - origin_.y()) / cell_m_;
    return c >= 0 && r >= 0 && c < occupied_.cols && r < occupied_.rows;
}

double ObstacleMap::clearance_m(const Eigen::Vector2d& p) const {
    if (!inside(p)) return 0.0;
    const int c = static_cast<int>((p.x() - origin_.x()) / cell_m_);
    const int r = static_cast<int>((p.y() - origin_.y()) / cell_m_);
    return clearance_cells_.at<float>(r, c) * cell_m_;
}

double ObstacleMap::exact_clearance_m(const Eigen::Vector2d& p) const {
    const double from_cell = clearance_m(p);
    if (from_cell > kExactWithin_m || !inside(p)) return from_cell;
    const std::optional<Eigen::Vector2d> nearest = nearest_obstacle(p, from_cell + 2.0 * cell_m_);
    return nearest ? (*nearest - p).norm() : from_cell;
}

std::optional<Eigen::Vector2d> ObstacleMap::nearest_obstacle(const Eigen::Vector2d& p, double within_m) const {
    const Eigen::Vector2d q = (p - origin_) / cell_m_;  // in cells
    const int reach = static_cast<int>(std::ceil(within_m / cell_m_)) + 1;
    const int c0 = static_cast<int>(q.x()), r0 = static_cast<int>(q.y());
    std::optional<Eigen::Vector2d> best;
    double best_sq = within_m * within_m;
    for (int r = std::max(0, r0 - reach); r <= std::min(occupied_.rows - 1, r0 + reach); ++r) {
        for (int c = std::max(0, c0 - reach); c <= std::min(occupied_.cols - 1, c0 + reach); ++c) {
            if (occupied_.at<std::uint8_t>(r, c) == 0) continue;
            const Eigen::Vector2d centre = origin_ + cell_m_ * Eigen::Vector2d(c + 0.5, r + 0.5);
            const double d_sq = (centre - p).squaredNorm();
            if (d_sq <= best_sq) best_sq = d_sq, best = centre;
        }
    }
    return best;
}

}  // namespace nbv::drivers
