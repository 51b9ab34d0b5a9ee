#include "nbv/engine/planning/view_rating.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/math/parallel.hpp"

namespace nbv {
namespace {

// What a beam ends on: nothing, unknown space or a wall; a wall's code also says its normal
// information, quantised (kWall + level * kNormalAngles + angle: anisotropy level / 3, normal
// angle in steps of 180 / kNormalAngles deg).
enum Kind : std::uint8_t { kNone = 0, kUnknown = 1, kWall = 2, kOpaque = 255 };
constexpr int kNormalAngles = 60, kAnisotropyLevels = 4;
constexpr double kWallThicknessRatio = 0.2;
static_assert(kWall + kNormalAngles * kAnisotropyLevels <= kOpaque);

std::uint8_t wall_code(const Eigen::Vector3d& m) {
    // M = a n n^T + (1 - a) / 2 I: a from the eigenvalues' difference, n from the larger one's vector.
    const double half_diff = 0.5 * (m.x() - m.z());
    const double radius = std::hypot(half_diff, m.y());
    const double a = std::clamp(2.0 * radius / std::max(m.x() + m.z(), 1e-12), 0.0, 1.0);
    double angle = 0.5 * std::atan2(m.y(), half_diff);  // the larger eigenvalue's direction
    if (angle < 0) angle += M_PI;
    const int level = static_cast<int>(std::lround(a * (kAnisotropyLevels - 1)));
    const int q = static_cast<int>(std::lround(angle / M_PI * kNormalAngles)) % kNormalAngles;
    return static_cast<std::uint8_t>(kWall + level * kNormalAngles + q);
}

Eigen::Vector3d code_information(int code) {
    const int level = (code - kWall) / kNormalAngles, q = (code - kWall) % kNormalAngles;
    const double a = static_cast<double>(level) / (kAnisotropyLevels - 1);
    const double angle = M_PI * q / kNormalAngles;
    const double c = std::cos(angle), s = std::sin(angle);
    return {a * c * c + 0.5 * (1 - a), a * c * s, a * s * s + 0.5 * (1 - a)};
}

/// The smallest eigenvalue of the symmetric 2 x 2 matrix (xx, xy, yy).
float smallest_eigenvalue(float xx, float xy, float yy) {
    return 0.5f * (xx + yy) - std::hypot(0.5f * (xx - yy), xy);
}

constexpr int kChunks = 2;  // direction chunks, each with its own sums (fixed: deterministic)

struct Sums {
    std::vector<float> bins;          ///< cell-major, orientation_bins per cell: G
    std::vector<float> unknown_bins;  ///< the unknown hits' part of G
    std::vector<std::uint16_t> wall_bins, unknown_count_bins;  ///< hits per bin
    std::vector<std::uint16_t> walls, unknowns;
    std::vector<float> info_xx, info_xy, info_yy;  ///< H's parts per bin (registrable_beams > 0)
};

void validate(const RatingParams& p) {
    if (p.beams < 8 || !(p.range_m > 0) || !(p.d_min_m > 0) || !(p.d_max_m > p.d_min_m) ||
        !(p.range_m > p.d_max_m) || p.orientation_bins < 1 || !(p.window_rad > 0) ||
        p.weight_wall < 0 || p.weight_unknown < 0 || !(p.registrable_beams >= 0)) {
        throw std::invalid_argument(
            "rating: need beams >= 8, 0 < d_min < d_max < range, orientation_bins >= 1, a positive "
            "window, weights >= 0 and registrable_beams >= 0");
    }
}

}  // namespace

double hit_weight(double d, const RatingParams& p) {
    if (d < 0 || d > p.range_m) return 0.0;
    if (d <= p.d_min_m) return d / p.d_min_m;
    if (d <= p.d_max_m) return 1.0;
    return (p.range_m - d) / (p.range_m - p.d_max_m);
}

Eigen::Vector3d wall_normal_information(const AttributedGrid& grid, int col, int row) {
    if (!grid.contains(col, row) || !grid.at(col, row).is_wall) return Eigen::Vector3d::Zero();
    constexpr int kRadius = 3;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d moments = Eigen::Matrix2d::Zero();
    int n = 0;
    for (int dr = -kRadius; dr <= kRadius; ++dr) {
        for (int dc = -kRadius; dc <= kRadius; ++dc) {
            if (!grid.contains(col + dc, row + dr) || !grid.at(col + dc, row + dr).is_wall) continue;
            const Eigen::Vector2d d(dc, dr);
            sum += d, moments += d * d.transpose(), ++n;
        }
    }
    const Eigen::Vector2d mean = sum / n;
    const Eigen::Matrix2d c = moments / n - mean * mean.transpose();
    const double trace = c.trace();
    if (trace <= 1e-12) return {0.5, 0.0, 0.5};  // a lone cell: no direction
    // (tr I - C) / tr = a n n^T + (1 - a) / 2 I, n the normal of the cells' line. A wall is
    // a line a few cells thick (its spread across under a fifth of that along, as for three
    // cells over seven): a line, whose surface holds its normal alone.
    const double half_diff = 0.5 * (c(0, 0) - c(1, 1));
    const double radius = std::hypot(half_diff, c(0, 1));
    const double along = 0.5 * trace + radius, across = 0.5 * trace - radius;
    if (across < kWallThicknessRatio * along) {
        const double angle = 0.5 * std::atan2(c(0, 1), half_diff) + 0.5 * M_PI;  // the normal
        const double nx = std::cos(angle), ny = std::sin(angle);
        return {nx * nx, nx * ny, ny * ny};
    }
    const Eigen::Matrix2d m = (trace * Eigen::Matrix2d::Identity() - c) / trace;
    return {m(0, 0), m(0, 1), m(1, 1)};
}

ViewRatings rate_views(const AttributedGrid& grid, const RatingParams& params,
                       const std::vector<std::uint8_t>& opaque) {
    validate(params);
    if (!opaque.empty() && opaque.size() != static_cast<std::size_t>(grid.cols()) * grid.rows()) {
        throw std::invalid_argument("rate_views: the opaque mask must have one entry per grid cell");
    }
    const int cols = grid.cols(), rows = grid.rows();
    const std::size_t n = static_cast<std::size_t>(cols) * rows;
    const int bins = params.orientation_bins;
    ViewRatings out;
    out.cols = cols, out.rows = rows;
    out.rating.assign(n, -1.0f);
    out.yaw_rad.assign(n, 0.0f);
    out.wall_hits.assign(n, 0);
    out.unknown_hits.assign(n, 0);
    out.gain.assign(n, 0.0f);
    out.opposite_gain.assign(n, 0.0f);
    out.opposite_wall_hits.assign(n, 0);
    out.window_wall_hits.assign(n, 0);
    out.window_unknown_hits.assign(n, 0);
    out.registrability.assign(n, 0.0f);
    out.window_beams = std::clamp(static_cast<int>(std::lround(params.window_rad / (2.0 * M_PI) * params.beams)), 1, params.beams);
    if (n == 0) return out;

    // The traced region: the explored cells' bounding box and one unexplored cell around it
    // (beyond, every beam would already have ended on unknown space).
    int c0 = cols, c1 = -1, r0 = rows, r1 = -1;
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            if (!grid.at(c, r).is_explored()) continue;
            c0 = std::min(c0, c), c1 = std::max(c1, c), r0 = std::min(r0, r), r1 = std::max(r1, r);
        }
    }
    if (c1 < 0) return out;
    c0 = std::max(0, c0 - 1), r0 = std::max(0, r0 - 1);
    c1 = std::min(cols - 1, c1 + 1), r1 = std::min(rows - 1, r1 + 1);
    const int sub_cols = c1 - c0 + 1, sub_rows = r1 - r0 + 1;
    const std::size_t m = static_cast<std::size_t>(sub_cols) * sub_rows;
    const bool registrable = params.registrable_beams > 0;
    std::array<Eigen::Vector3f, 256> information{};  // per wall code
    for (int code = kWall; code < kWall + kNormalAngles * kAnisotropyLevels; ++code) {
        information[code] = code_information(code).cast<float>();
    }
    std::vector<std::uint8_t> own(m);
    std::vector<std::uint32_t> candidates;  // indices in the traced region
    for (int r = r0; r <= r1; ++r) {
        for (int c = c0; c <= c1; ++c) {
            const GridCell& cell = grid.at(c, r);
            const std::size_t i = static_cast<std::size_t>(r - r0) * sub_cols + (c - c0);
            if (!opaque.empty() && opaque[static_cast<std::size_t>(r) * cols + c]) {
                own[i] = kOpaque;
            } else if (cell.is_wall) {
                own[i] = registrable ? wall_code(wall_normal_information(grid, c, r)) : std::uint8_t{kWall};
            } else {
                own[i] = cell.is_explored() ? kNone : kUnknown;
            }
            if (cell.is_ground && !cell.is_near_obstacle) candidates.push_back(static_cast<std::uint32_t>(i));
        }
    }
    out.candidates = candidates.size();
    const double cell_m = grid.config().cell_m;
    Sums sums[kChunks];
    parallel_chunks(static_cast<std::size_t>(params.beams), kChunks, params.threads,
                    [&](int chunk, std::size_t first, std::size_t last) {
        Sums& s = sums[chunk];
        s.bins.assign(candidates.size() * bins, 0.0f);
        s.unknown_bins.assign(candidates.size() * bins, 0.0f);
        s.wall_bins.assign(candidates.size() * bins, 0);
        s.unknown_count_bins.assign(candidates.size() * bins, 0);
        s.walls.assign(candidates.size(), 0);
        s.unknowns.assign(candidates.size(), 0);
        if (registrable) {
            for (auto* v : {&s.info_xx, &s.info_xy, &s.info_yy}) v->assign(candidates.size() * bins, 0.0f);
        }
        std::vector<std::uint16_t> steps(m);
        std::vector<std::uint8_t> kind(m);
        for (std::size_t k = first; k < last; ++k) {
            const double angle = 2.0 * M_PI * (static_cast<double>(k) + 0.5) / params.beams;
            const double dx = std::cos(angle), dy = std::sin(angle);
            const bool x_major = std::abs(dx) >= std::abs(dy);
            const int major_n = x_major ? sub_cols : sub_rows, minor_n = x_major ? sub_rows : sub_cols;
            const int dir = (x_major ? dx : dy) > 0 ? 1 : -1;
            const double slope = x_major ? dy / std::abs(dx) : dx / std::abs(dy);  // minor per step
            const double step_m = cell_m * std::sqrt(1.0 + slope * slope);
            const int max_steps = static_cast<int>(params.range_m / step_m) + 1;
            const int bin = static_cast<int>(std::floor(angle / (2.0 * M_PI) * bins)) % bins;
            // Along the ray u = 0, 1, ... (u = major index counted in the ray's direction), the
            // family's minor offset is round(u * slope): a cell's next one is u + 1 and its minor
            // index plus the difference of that at u + 1 and u.
            const auto index = [&](int major, int minor) {
                return x_major ? static_cast<std::size_t>(minor) * sub_cols + major
                               : static_cast<std::size_t>(major) * sub_cols + minor;
            };
            for (int step = 0; step < major_n; ++step) {
                const int major = dir > 0 ? major_n - 1 - step : step;  // far end first
                const int u = dir > 0 ? major : major_n - 1 - major;
                const int delta = static_cast<int>(std::lround((u + 1) * slope)) -
                                  static_cast<int>(std::lround(u * slope));
                for (int minor = 0; minor < minor_n; ++minor) {
                    const std::size_t i = index(major, minor);
                    if (own[i] != kNone) {
                        steps[i] = 0, kind[i] = own[i];
                        continue;
                    }
                    const int next_major = major + dir, next_minor = minor + delta;
                    if (next_major < 0 || next_major >= major_n || next_minor < 0 || next_minor >= minor_n) {
                        steps[i] = 1, kind[i] = kUnknown;  // off the grid: never seen
                        continue;
                    }
                    const std::size_t j = index(next_major, next_minor);
                    const int d = steps[j] + 1;
                    if (kind[j] == kNone || d > max_steps) {
                        steps[i] = static_cast<std::uint16_t>(std::min(d, 65535)), kind[i] = kNone;
                    } else {
                        steps[i] = static_cast<std::uint16_t>(d), kind[i] = kind[j];
                    }
                }
            }
            for (std::size_t q = 0; q < candidates.size(); ++q) {
                const std::uint32_t i = candidates[q];
                if (kind[i] == kNone || kind[i] == kOpaque) continue;
                const bool wall = kind[i] >= kWall;
                const double g = hit_weight(steps[i] * step_m, params);
                const double w = g * (wall ? params.weight_wall : params.weight_unknown);
                const std::size_t b = q * bins + bin;
                s.bins[b] += static_cast<float>(w);
                if (wall) {
                    ++s.walls[q], ++s.wall_bins[b];
                    if (registrable) {
                        const Eigen::Vector3f& info = information[kind[i]];
                        const float gf = static_cast<float>(g);
                        s.info_xx[b] += gf * info.x(), s.info_xy[b] += gf * info.y(), s.info_yy[b] += gf * info.z();
                    }
                } else {
                    ++s.unknowns[q], ++s.unknown_count_bins[b];
                    s.unknown_bins[b] += static_cast<float>(w);
                }
            }
        }
    });
    // The best orientation: the window's bins summed around each centre.
    const int window = std::clamp(static_cast<int>(std::lround(params.window_rad / (2.0 * M_PI) * bins)), 1, bins);
    std::vector<float> cell_bins(bins), xx_bins(bins), xy_bins(bins), yy_bins(bins);
    const auto score = [&](float g, float xx, float xy, float yy) {
        if (!registrable) return g;
        const float lambda = std::max(0.0f, smallest_eigenvalue(xx, xy, yy));
        return g * std::min(1.0f, lambda / static_cast<float>(params.registrable_beams));
    };
    for (std::size_t q = 0; q < candidates.size(); ++q) {
        const std::uint32_t local = candidates[q];
        const std::size_t i = static_cast<std::size_t>(local / sub_cols + r0) * cols + (local % sub_cols + c0);
        // Every chunk ran (parallel_chunks calls each one), so each has its sums.
        for (int b = 0; b < bins; ++b) {
            cell_bins[b] = xx_bins[b] = xy_bins[b] = yy_bins[b] = 0.0f;
            for (const Sums& s : sums) {
                cell_bins[b] += s.bins[q * bins + b];
                if (!registrable) continue;
                xx_bins[b] += s.info_xx[q * bins + b], xy_bins[b] += s.info_xy[q * bins + b];
                yy_bins[b] += s.info_yy[q * bins + b];
            }
        }
        for (const Sums& s : sums) out.wall_hits[i] += s.walls[q], out.unknown_hits[i] += s.unknowns[q];
        float g_sum = 0.0f, xx = 0.0f, xy = 0.0f, yy = 0.0f;
        for (int b = 0; b < window; ++b) g_sum += cell_bins[b], xx += xx_bins[b], xy += xy_bins[b], yy += yy_bins[b];
        float best = score(g_sum, xx, xy, yy), best_g = g_sum;
        int best_start = 0;
        for (int start = 1; start < bins && window < bins; ++start) {
            const int in = (start + window - 1) % bins, out_bin = start - 1;
            g_sum += cell_bins[in] - cell_bins[out_bin];
            xx += xx_bins[in] - xx_bins[out_bin], xy += xy_bins[in] - xy_bins[out_bin];
            yy += yy_bins[in] - yy_bins[out_bin];
            const float rated = score(g_sum, xx, xy, yy);
            if (rated > best) best = rated, best_g = g_sum, best_start = start;
        }
        out.rating[i] = best_g;
        out.yaw_rad[i] = static_cast<float>(wrap_angle(2.0 * M_PI * (best_start + 0.5 * window) / bins));
        // The unknown hits' part of G and the hits of the window of `window` bins from `first`.
        struct WindowHits { float gain = 0.0f; int walls = 0, unknowns = 0; };
        const auto window_hits = [&](int first) {
            WindowHits h;
            for (int k = 0; k < window; ++k) {
                const std::size_t b = q * bins + (first + k) % bins;
                for (const Sums& s : sums) h.gain += s.unknown_bins[b], h.walls += s.wall_bins[b], h.unknowns += s.unknown_count_bins[b];
            }
            return h;
        };
        const WindowHits hits = window_hits(best_start);
        float best_xx = 0.0f, best_xy = 0.0f, best_yy = 0.0f;
        for (int k = 0; k < window; ++k) {
            const int bin = (best_start + k) % bins;
            best_xx += xx_bins[bin], best_xy += xy_bins[bin], best_yy += yy_bins[bin];
        }
        out.registrability[i] = registrable ? std::max(0.0f, smallest_eigenvalue(best_xx, best_xy, best_yy)) : 0.0f;
        out.gain[i] = hits.gain;
        // The window facing the other way (bins / 2 on: pi, to the bin) for a second image.
        const WindowHits opposite = window_hits(best_start + bins / 2);
        out.opposite_gain[i] = opposite.gain;
        out.opposite_wall_hits[i] = static_cast<std::uint16_t>(opposite.walls);
        out.window_wall_hits[i] = static_cast<std::uint16_t>(hits.walls);
        out.window_unknown_hits[i] = static_cast<std::uint16_t>(hits.unknowns);
    }
    return out;
}

BeamHit cast_beam(const AttributedGrid& grid, int col, int row, double angle, double range_m) {
    const Eigen::Vector2d start = grid.cell_center(col, row);
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    const double step = grid.config().cell_m / 8.0;
    for (double d = step; d <= range_m; d += step) {
        const auto c = grid.cell_of(start + d * dir);
        if (!c) return {d, BeamHit::Kind::Unknown};
        const GridCell& cell = grid.at(c->x(), c->y());
        if (cell.is_wall) return {d, BeamHit::Kind::Wall};
        if (!cell.is_explored()) return {d, BeamHit::Kind::Unknown};
    }
    return {};
}

}  // namespace nbv
