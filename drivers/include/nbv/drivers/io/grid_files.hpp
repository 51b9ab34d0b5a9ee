#pragma once
// The attributed grid as a map for ROS's map_server: `grid.png` (one pixel per cell, north up:
// walls and low obstacles black 0, free ground white 254, unknown grey 205) and `grid.yaml`
// (image, resolution in m per pixel, origin [x, y, yaw] of the lower-left pixel, negate,
// occupied_thresh, free_thresh).
#include <array>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

#include "nbv/engine/planning/attributed_grid.hpp"

namespace nbv::drivers {

/// Writes `stem`.png and `stem`.yaml into `dir` (atomically, each); throws FileError.
void write_grid_map(const std::filesystem::path& dir, const AttributedGrid& grid,
                    const std::string& stem = "grid");

/// The colors of grid_attribute_image, in the legend's order.
enum class GridAttributeColor { Unknown, Ground, SeenFree, Driven, NearObstacle, Blocked, LowObstacle, HighObstacle, Wall };
struct GridLegendEntry {
    GridAttributeColor attribute;
    const char* name;
    std::array<std::uint8_t, 3> bgr;
};
const std::vector<GridLegendEntry>& grid_attribute_legend();

/// The attributes as colors, `scale` pixels per cell, north up: unknown grey, ground with floor
/// points white, ground known free without a point of its own (a beam passed low over it on its
/// way to the floor beyond, as through a door) pale yellow, floor the robot drove over light green,
/// near obstacle light blue, blocked (the centre cannot pass) blue,
/// low obstacle orange, high obstacle only (lintels, table tops above the platform) red, wall
/// black. BGR, 8 bit.
cv::Mat grid_attribute_image(const AttributedGrid& grid, int scale = 1);

}  // namespace nbv::drivers
