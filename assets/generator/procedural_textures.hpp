#pragma once
// Seeded procedural textures for the built-in building (8-bit BGR, 256 x 256).
#include <opencv2/core.hpp>
#include <cstdint>

namespace nbv::assets {

cv::Mat wood_planks_texture(std::uint64_t seed);
cv::Mat carpet_texture(std::uint64_t seed);
cv::Mat floor_tiles_texture();
cv::Mat brick_texture(std::uint64_t seed);
/// A high-contrast poster (checkerboard, disc and bars): strong structure for camera calibration.
cv::Mat calibration_poster_texture();
cv::Mat bookshelf_texture(std::uint64_t seed);

}  // namespace nbv::assets
