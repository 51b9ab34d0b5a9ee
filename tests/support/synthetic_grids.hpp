#pragma once
// Points of simple floor plans for grid and planning tests: a floor and walls sampled densely.
#include <Eigen/Core>
#include <vector>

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

}  // namespace nbv::testing
