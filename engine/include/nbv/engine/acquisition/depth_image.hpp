#pragma once
// One RoSi depth image: a grid of rows (scan lines, one per beta) by columns (points along the
// line, one per alpha). Every cell keeps its range, remission, angles and status, so the grid
// neighbourhood is available to every later step (filtering, triangulation, normals).
#include <Eigen/Core>
#include <cstdint>
#include <string_view>
#include <vector>

#include "nbv/engine/acquisition/rosi_geometry.hpp"

namespace nbv {

enum class PointStatus : std::uint8_t {
    Valid = 0,
    NoReturn,     ///< no echo within the range (unreflected beam)
    OutOfRange,   ///< closer than the minimum or beyond the maximum range
    MixedReturn,  ///< beam reflected by a foreground and a background object
    RobotBody,    ///< the robot itself
};

std::string_view to_string(PointStatus status);

struct DepthImage {
    int rows = 0;  ///< scan lines
    int cols = 0;  ///< points per line
    std::vector<float> range_m;
    std::vector<float> remission;  ///< in [0, 1]
    std::vector<float> alpha_rad;  ///< per cell: real lines are taken while the plane turns
    std::vector<float> beta_rad;
    std::vector<PointStatus> status;
    double max_range_m = 8.0;
    double min_range_m = 0.1;
    double stamp_s = 0.0;  ///< time at the end of the image
    /// The rows' nominal beta step (the geometry's): row r is meant at beta r * step, while each
    /// cell keeps the angles it was measured at (a real line is turned a little off its row's).
    double beta_step_rad = 0.0;

    /// An image of the geometry's size with its angles set, all cells NoReturn.
    static DepthImage empty(const RosiGeometry& geometry);

    int index(int row, int col) const { return row * cols + col; }
    int size() const { return rows * cols; }
    bool valid(int i) const { return status[i] == PointStatus::Valid; }
    /// The paper's formula for cell i, in the scanner frame.
    Eigen::Vector3f point(int i) const;
    int count(PointStatus s) const;
    /// True when the rows span exactly a half turn of beta (rows * beta_step_rad): then the row after the last is the
    /// first one with its columns reversed (beta + 180 deg at alpha is beta at 180 deg - alpha).
    bool wraps_half_turn() const;
};

}  // namespace nbv
