// Rating of views on a synthetic grid: the traced beams against beams marched one by one, and
// the choice they lead to.
#include <gtest/gtest.h>

#include <cmath>

#include "nbv/engine/planning/view_rating.hpp"
#include "synthetic_grids.hpp"

namespace nbv {
namespace {

// A room 6 x 5 m explored (floor, ceiling), walled all round except a 1 m opening in the east
// wall at y 2-3 m; beyond it nothing is known.
AttributedGrid room_with_opening() {
    std::vector<Eigen::Vector3f> points;
    testing::add_floor(points, 0.0f, 6.0f, 0.0f, 5.0f);
    const auto wall = [&](float x0, float x1, float y0, float y1) { testing::add_wall(points, x0, x1, y0, y1); };
    wall(0.0f, 6.0f, 0.0f, 0.04f);
    wall(0.0f, 6.0f, 4.96f, 5.0f);
    wall(0.0f, 0.04f, 0.0f, 5.0f);
    wall(5.96f, 6.0f, 0.0f, 2.0f);
    wall(5.96f, 6.0f, 3.0f, 5.0f);
    AttributedGrid grid;
    grid.add_points(points);
    grid.update_indirect();
    return grid;
}

TEST(ViewRating, WeightFunctionIsThePapersPiecewiseLinearOne) {
    const RatingParams p;
    EXPECT_DOUBLE_EQ(hit_weight(0.25, p), 0.5);
    EXPECT_DOUBLE_EQ(hit_weight(3.0, p), 1.0);
    EXPECT_DOUBLE_EQ(hit_weight(6.5, p), 0.5);
    EXPECT_DOUBLE_EQ(hit_weight(8.5, p), 0.0);
}

TEST(ViewRating, TracedBeamsAgreeWithBeamsMarchedOneByOne) {
    const AttributedGrid grid = room_with_opening();
    const RatingParams params;
    const ViewRatings ratings = rate_views(grid, params);
    EXPECT_GT(ratings.candidates, 3000u);
    int checked = 0;
    for (const Eigen::Vector2d& xy : {Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(3.0, 2.5),
                                     Eigen::Vector2d(5.0, 2.4), Eigen::Vector2d(2.2, 4.1)}) {
        const Eigen::Vector2i c = *grid.cell_of(xy);
        ASSERT_GE(ratings.at(c.x(), c.y()), 0.0f) << "not a candidate";
        double g = 0;
        int walls = 0, unknowns = 0;
        for (int k = 0; k < params.beams; ++k) {
            const BeamHit hit = cast_beam(grid, c.x(), c.y(), 2 * M_PI * (k + 0.5) / params.beams, params.range_m);
            if (hit.kind == BeamHit::Kind::None) continue;
            g += hit_weight(hit.distance_m, params);
            (hit.kind == BeamHit::Kind::Wall ? walls : unknowns)++;
        }
        const std::size_t i = static_cast<std::size_t>(c.y()) * ratings.cols + c.x();
        SCOPED_TRACE(::testing::Message() << xy.transpose());
        EXPECT_NEAR(ratings.at(c.x(), c.y()), g, 0.03 * g);  // digital lines: within a cell
        EXPECT_NEAR(ratings.wall_hits[i], walls, 0.02 * params.beams);
        EXPECT_NEAR(ratings.unknown_hits[i], unknowns, 0.02 * params.beams);
        ++checked;
    }
    EXPECT_EQ(checked, 4);
}

TEST(ViewRating, TheOpeningIsWhatAViewWants) {
    const AttributedGrid grid = room_with_opening();
    RatingParams params;
    params.weight_wall = 0.1;       // exploring: unknown space counts
    params.weight_unknown = 1.0;
    params.window_rad = M_PI;       // a 180 deg scanner
    const ViewRatings r = rate_views(grid, params);
    const Eigen::Vector2i near_opening = *grid.cell_of({5.0, 2.5});
    const Eigen::Vector2i corner = *grid.cell_of({0.8, 0.8});
    EXPECT_GT(r.at(near_opening.x(), near_opening.y()), 2.0f * r.at(corner.x(), corner.y()));
    const std::size_t i = static_cast<std::size_t>(near_opening.y()) * r.cols + near_opening.x();
    EXPECT_GT(r.unknown_hits[i], 50);
    // The chosen 180 deg window holds the whole opening (east, +-26 deg seen from here).
    const double yaw = std::remainder(r.yaw_rad[i], 2 * M_PI);
    EXPECT_LT(std::abs(yaw), M_PI / 2 - std::atan2(0.5, 1.0) + 0.05);
    // Walls and cells near them are no candidates.
    const Eigen::Vector2i wall = *grid.cell_of({0.02, 2.5}), near_wall = *grid.cell_of({0.3, 2.5});
    EXPECT_LT(r.at(wall.x(), wall.y()), 0.0f);
    EXPECT_LT(r.at(near_wall.x(), near_wall.y()), 0.0f);
    // The same ratings whatever the threads.
    params.threads = 1;
    EXPECT_EQ(rate_views(grid, params).rating, r.rating);
    params.d_max_m = 9.0;
    EXPECT_THROW(rate_views(grid, params), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
