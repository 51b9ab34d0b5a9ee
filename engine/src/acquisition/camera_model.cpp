#include "nbv/engine/acquisition/camera_model.hpp"

#include <algorithm>
#include <cmath>

namespace nbv {

float GrayImage::bilinear(double u, double v) const {
    const int x0 = std::clamp(static_cast<int>(std::floor(u)), 0, width - 1);
    const int y0 = std::clamp(static_cast<int>(std::floor(v)), 0, height - 1);
    const int x1 = std::min(x0 + 1, width - 1);
    const int y1 = std::min(y0 + 1, height - 1);
    const float fx = static_cast<float>(u - x0);
    const float fy = static_cast<float>(v - y0);
    const float top = at(x0, y0) * (1.0f - fx) + at(x1, y0) * fx;
    const float bottom = at(x0, y1) * (1.0f - fx) + at(x1, y1) * fx;
    return top * (1.0f - fy) + bottom * fy;
}

// Rec. 709 luma, the same rule the simulated world uses for remission.
GrayImage to_gray(const RgbImage& image) {
    GrayImage gray{image.width, image.height, {}};
    gray.value.resize(static_cast<std::size_t>(image.width) * image.height);
    for (std::size_t i = 0; i < gray.value.size(); ++i) {
        const std::uint8_t* p = &image.rgb[3 * i];
        gray.value[i] = (0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2]) / 255.0f;
    }
    return gray;
}

}  // namespace nbv
