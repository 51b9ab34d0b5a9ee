#pragma once
// Points of simple floor plans for grid and planning tests: a floor and walls sampled densely.
#include <Eigen/Core>
#include <vector>

#include "nbv/engine/planning/attributed_grid.hpp"

namespace nbv::testing {

/// Adds a floor [x0, x1] x [y0, y1] at z = 0, sampled every 2 cm.
inline void add_floor(std::vector<Eigen::Vector3f>& points, float x0, float x1, float y0, float y1) {
    for (float x = x0 + 0.01f; x < x1; x += 0.02f) {
        for (float y = y0 + 0.01f; y < y1; y += 0.02f) points.emplace_back(x, y, 0.0f);
    }
}

/// Adds a wall over [x0, x1] x [y0, y1] from 0.1 to 2.3 m high, sampled every 2 cm and 10 cm.
inline void add_wall(std::vector<Eigen::Vector3f>& points, float x0, float x1, float y0, float y1) {
    for (float x = x0; x <= x1; x += 0.02f) {
        for (float y = y0; y <= y1; y += 0.02f) {
            for (float z = 0.1f; z < 2.3f; z += 0.1f) points.emplace_back(x, y, z);
        }
    }
}

/// The grid these floor plans are laid out for: the paper's 0.8 m platform's footprint (radius
/// 0.4 m, assets/robots/rosete-0.8m.yaml), with 0-5 cm to spare in their narrow openings.
inline GridConfig wide_footprint() {
    GridConfig config;
    config.robot_radius_m = 0.40;
    return config;
}

/// A grid of `points` with its indirect attributes up to date.
inline AttributedGrid grid_of(const std::vector<Eigen::Vector3f>& points, const GridConfig& config = wide_footprint()) {
    AttributedGrid grid(config);
    grid.add_points(points);
    grid.update_indirect();
    return grid;
}

/// Two rooms (x 0-4, 4-8, y 0-4) with an opening at y 1.55 to 1.55 + width in the wall x = 4,
/// a lintel from 2.0 m over it when `lintel`; the grid's indirect attributes up to date.
inline std::vector<Eigen::Vector3f> rooms_with_opening_points(float width, bool lintel) {
    std::vector<Eigen::Vector3f> points;
    add_floor(points, 0.0f, 8.0f, 0.0f, 4.0f);
    add_wall(points, 0.0f, 8.0f, 0.0f, 0.04f);
    add_wall(points, 0.0f, 8.0f, 3.96f, 4.0f);
    add_wall(points, 0.0f, 0.04f, 0.0f, 4.0f);
    add_wall(points, 7.96f, 8.0f, 0.0f, 4.0f);
    add_wall(points, 3.98f, 4.02f, 0.0f, 1.55f);
    add_wall(points, 3.98f, 4.02f, 1.55f + width, 4.0f);
    if (lintel) {
        for (float y = 1.55f; y <= 1.55f + width; y += 0.02f) {
            for (float x = 3.98f; x <= 4.02f; x += 0.02f) {
                for (float z = 2.0f; z < 2.3f; z += 0.05f) points.emplace_back(x, y, z);
            }
        }
    }
    return points;
}

inline AttributedGrid rooms_with_opening(float width, bool lintel) {
    return grid_of(rooms_with_opening_points(width, lintel));
}

}  // namespace nbv::testing
