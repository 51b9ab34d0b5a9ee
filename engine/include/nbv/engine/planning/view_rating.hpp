#pragma once
// Rating of next views on the attributed grid (paper, section III.B). From every ground cell
// that is not near an obstacle, beams are followed in all directions until they reach a wall
// (a hit t_h) or an unexplored cell (a hit t_u); a hit at distance d counts g(d), weighted by
// w_h or w_u:
//     G = sum w_h g(d) t_h + sum w_u g(d) t_u,
//     g(d) = d / d_min (d <= d_min), 1 (d <= d_max), (d_r - d) / (d_r - d_max) (d <= d_r), 0 beyond.
// The beams are cast once for all orientations; a view's rating sums the beams inside the
// scanner's horizontal window around its orientation.
//
// Beyond the paper, a view can be asked to be registrable: the known walls its window sees must
// constrain every horizontal direction. Each wall cell has a horizontal normal information
// M = a n n^T + (1 - a) / 2 I from its neighbouring wall cells (n their line's normal, a its
// anisotropy: 1 on a straight wall, less at a corner); a window's wall hits sum g(d) M into H, and
// lambda_min(H) counts the weighted beams that hold the weakest horizontal direction of a
// point-to-plane registration. A window then rates G min(1, lambda_min / registrable_beams): in a
// corridor whose known walls all run along it, looking into the unknown rates 0 however much it
// would add, since nothing in the window would hold the image along the corridor.
//
// The beams of all cells are traced together, one direction at a time: along a direction every
// cell's distance to its terminating cell is the next cell's plus one step, along digital lines
// of one family (within a cell of the true line), so the work is cells x directions.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "nbv/engine/planning/attributed_grid.hpp"

namespace nbv {

struct RatingParams {
    int beams = 720;                 ///< directions over 360 deg (0.5 deg)
    double range_m = 8.0;            ///< d_r, the scanner's range
    double d_min_m = 0.5;            ///< g rises to 1 up to here
    double d_max_m = 5.0;            ///< g stays 1 up to here, then falls to 0 at d_r
    double weight_wall = 1.0;        ///< w_h
    double weight_unknown = 1.0;     ///< w_u
    double window_rad = 6.283185307179586;  ///< the scan's horizontal window (RoSi: a full turn)
    int orientation_bins = 72;       ///< orientations tried (5 deg)
    /// lambda_min(H) at which a window's rating is no longer scaled down (above); 0: off, G alone.
    double registrable_beams = 0.0;
    int threads = 0;                 ///< 0: all cores; results do not depend on it
};

/// g(d) above.
double hit_weight(double distance_m, const RatingParams& params);

struct ViewRatings {
    int cols = 0, rows = 0;
    /// G of the best orientation per cell (the paper's G; with registrable_beams the best is the
    /// one of most G * registrable_share); negative where not a candidate.
    std::vector<float> rating;
    std::vector<float> yaw_rad;       ///< the best orientation's centre
    std::vector<std::uint16_t> wall_hits, unknown_hits;  ///< over all beams (360 deg)
    /// The best orientation's parts: the unknown hits' share of G (what a view would add) and the
    /// hits t_h, t_u inside its window.
    std::vector<float> gain;
    /// The same for the window facing the other way (centred at yaw_rad + pi): what a second
    /// image at the same place would add, and the known walls it would see.
    std::vector<float> opposite_gain;
    std::vector<std::uint16_t> opposite_wall_hits;
    std::vector<std::uint16_t> window_wall_hits, window_unknown_hits;
    /// lambda_min(H) of the best orientation's window (0 where registrable_beams is 0).
    std::vector<float> registrability;
    int window_beams = 0;  ///< beams inside one window
    std::size_t candidates = 0;
    float at(int col, int row) const { return rating[index(col, row)]; }
    /// min(1, registrability / registrable_beams) at i; 1 where registrable_beams is 0.
    float registrable_share(std::size_t i, const RatingParams& params) const {
        return params.registrable_beams > 0
                   ? std::min(1.0f, registrability[i] / static_cast<float>(params.registrable_beams))
                   : 1.0f;
    }
    std::size_t index(int col, int row) const { return static_cast<std::size_t>(row) * cols + col; }
};

/// Rates every candidate cell (isGround and not isNearObstacle); throws std::invalid_argument
/// for bad parameters. The grid's indirect attributes must be up to date. Beams end unrated on
/// the cells `opaque` marks (one entry per cell, row-major; empty: none), as the exploration's
/// doors not crossed yet: what lies behind them is another space's.
ViewRatings rate_views(const AttributedGrid& grid, const RatingParams& params = {},
                       const std::vector<std::uint8_t>& opaque = {});

struct BeamHit {
    double distance_m = 0.0;
    enum class Kind { None, Wall, Unknown } kind = Kind::None;
};

/// A wall cell's normal information M (xx, xy, yy) from the wall cells within three cells of
/// it: n n^T where they form a line (a wall a few cells thick), the mixture above elsewhere (a
/// corner, a jamb's end, a lone cell); zero where the cell is no wall.
Eigen::Vector3d wall_normal_information(const AttributedGrid& grid, int col, int row);

/// One beam from the centre of (col, row) in direction angle_rad, marched in small steps (the
/// reference the traced beams are tested against, and the explanation of a chosen view).
BeamHit cast_beam(const AttributedGrid& grid, int col, int row, double angle_rad, double range_m);

}  // namespace nbv
