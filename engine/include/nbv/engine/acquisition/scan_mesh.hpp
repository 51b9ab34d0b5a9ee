#pragma once
// A triangulated, colored depth image: what acquisition hands to registration and rendering.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace nbv {

using Rgb8 = std::array<std::uint8_t, 3>;

struct ScanMesh {
    std::vector<Eigen::Vector3f> vertices;  ///< scanner frame unless said otherwise
    std::vector<Eigen::Vector3f> normals;   ///< unit, facing the scanner; zero where unknown
    std::vector<float> remission;           ///< in [0, 1]
    std::vector<Rgb8> colors;               ///< camera color, or remission grey where unseen
    std::vector<std::uint8_t> has_camera_color;
    std::vector<std::array<std::uint32_t, 3>> triangles;  ///< counter-clockwise seen from the scanner
    std::vector<std::int32_t> cell;         ///< depth image cell of each vertex

    std::size_t size() const { return vertices.size(); }
};

}  // namespace nbv
