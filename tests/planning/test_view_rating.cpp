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

TEST(ViewRating, BeamsEndUnratedOnOpaqueCells) {
    // The opening masked, as the exploration masks a door not crossed yet: what lies behind it
    // is no gain.
    const AttributedGrid grid = room_with_opening();
    RatingParams params;
    params.window_rad = M_PI;
    std::vector<std::uint8_t> opaque(static_cast<std::size_t>(grid.cols()) * grid.rows(), 0);
    for (int row = 0; row < grid.rows(); ++row) {
        for (int col = 0; col < grid.cols(); ++col) {
            const Eigen::Vector2d xy = grid.cell_center(col, row);
            if (xy.x() > 5.95 && xy.x() < 6.15 && xy.y() > 1.98 && xy.y() < 3.02 && !grid.at(col, row).is_wall) {
                opaque[static_cast<std::size_t>(row) * grid.cols() + col] = 1;
            }
        }
    }
    const ViewRatings open = rate_views(grid, params), masked = rate_views(grid, params, opaque);
    const Eigen::Vector2i c = *grid.cell_of({5.0, 2.5});
    const std::size_t i = static_cast<std::size_t>(c.y()) * open.cols + c.x();
    EXPECT_GT(open.unknown_hits[i], 50);
    EXPECT_GT(open.gain[i], 40.0f);
    EXPECT_EQ(masked.unknown_hits[i], 0);
    EXPECT_EQ(masked.gain[i], 0.0f);
    // The walls as before, but for a few beams grazing the jambs' ends through the mask.
    EXPECT_NEAR(masked.wall_hits[i], open.wall_hits[i], 0.01 * params.beams);
    EXPECT_EQ(masked.candidates, open.candidates);
    opaque.pop_back();
    EXPECT_THROW(rate_views(grid, params, opaque), std::invalid_argument);
}

// A corridor 2 m wide explored from its closed west end (x = 0) to x = 6; beyond, unknown.
AttributedGrid corridor_end() {
    std::vector<Eigen::Vector3f> points;
    testing::add_floor(points, 0.0f, 6.0f, 0.0f, 2.0f);
    testing::add_wall(points, 0.0f, 6.0f, 0.0f, 0.04f);
    testing::add_wall(points, 0.0f, 6.0f, 1.96f, 2.0f);
    testing::add_wall(points, 0.0f, 0.04f, 0.0f, 2.0f);
    return testing::grid_of(points);
}

TEST(ViewRating, AWallCellsNormalInformationFollowsItsNeighbours) {
    const AttributedGrid grid = corridor_end();
    // Along the south wall (y = 0): the normal is y.
    const Eigen::Vector2i side = *grid.cell_of({3.0, 0.02});
    const Eigen::Vector3d m = wall_normal_information(grid, side.x(), side.y());
    EXPECT_NEAR(m.x(), 0.0, 0.05);
    EXPECT_NEAR(m.y(), 0.0, 0.05);
    EXPECT_NEAR(m.z(), 1.0, 0.05);
    // The end wall (x = 0): the normal is x.
    const Eigen::Vector2i end = *grid.cell_of({0.02, 1.0});
    EXPECT_NEAR(wall_normal_information(grid, end.x(), end.y()).x(), 1.0, 0.05);
    // The corner holds both directions; a cell that is no wall holds nothing.
    const Eigen::Vector2i corner = *grid.cell_of({0.02, 0.02});
    const Eigen::Vector3d c = wall_normal_information(grid, corner.x(), corner.y());
    EXPECT_GT(std::min(c.x(), c.z()), 0.2);
    EXPECT_NEAR(c.x() + c.z(), 1.0, 1e-9);
    const Eigen::Vector2i floor = *grid.cell_of({3.0, 1.0});
    EXPECT_EQ(wall_normal_information(grid, floor.x(), floor.y()), Eigen::Vector3d::Zero());
}

TEST(ViewRating, InACorridorARegistrableViewLooksAtWhatHoldsItAlongTheCorridor) {
    const AttributedGrid grid = corridor_end();
    RatingParams params;
    params.weight_wall = 0.15;
    params.window_rad = M_PI;
    const Eigen::Vector2i c = *grid.cell_of({4.5, 1.0});
    const std::size_t i = static_cast<std::size_t>(c.y()) * grid.cols() + c.x();
    // G alone looks east: its window holds the whole open end (+-34 deg seen from here), where
    // the known walls all run along the corridor.
    const ViewRatings plain = rate_views(grid, params);
    EXPECT_LT(std::abs(plain.yaw_rad[i]), M_PI / 2 - std::atan2(1.0, 1.5) + 0.05);
    EXPECT_EQ(plain.registrability[i], 0.0f);
    EXPECT_EQ(plain.registrable_share(i, params), 1.0f);
    // Asked to be registrable, it turns until its window holds enough of the end wall (4.5 m
    // off, within +-12.5 deg of west; a beam on it holds about one beam's worth along x).
    params.registrable_beams = 8.0;
    const ViewRatings held = rate_views(grid, params);
    EXPECT_GT(std::abs(held.yaw_rad[i]) + M_PI / 2, M_PI - std::atan2(1.0, 4.5) + 8 * M_PI / 360);
    EXPECT_GE(held.registrability[i], 8.0f);
    EXPECT_EQ(held.registrable_share(i, params), 1.0f);
    EXPECT_LT(held.rating[i], plain.rating[i]);
    // Near the end wall every window sees it: the plain choice stands.
    const Eigen::Vector2i near_end = *grid.cell_of({1.0, 1.0});
    const std::size_t j = static_cast<std::size_t>(near_end.y()) * grid.cols() + near_end.x();
    EXPECT_FLOAT_EQ(held.rating[j], plain.rating[j]);
    EXPECT_FLOAT_EQ(held.yaw_rad[j], plain.yaw_rad[j]);
    params.registrable_beams = -1.0;
    EXPECT_THROW(rate_views(grid, params), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
