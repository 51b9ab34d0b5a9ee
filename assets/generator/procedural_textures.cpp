#include "procedural_textures.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "nbv/engine/math/random.hpp"

namespace nbv::assets {
namespace {

constexpr int kSize = 256;

cv::Scalar bgr(double r, double g, double b) { return cv::Scalar(b * 255, g * 255, r * 255); }

void add_noise(cv::Mat& image, Rng& rng, double sigma) {
    for (int y = 0; y < image.rows; ++y) {
        for (int x = 0; x < image.cols; ++x) {
            const double n = rng.normal() * sigma;
            cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
            for (int k = 0; k < 3; ++k) p[k] = cv::saturate_cast<uchar>(p[k] + n);
        }
    }
}

}  // namespace

cv::Mat wood_planks_texture(std::uint64_t seed) {
    Rng rng(seed);
    cv::Mat image(kSize, kSize, CV_8UC3);
    const int planks = 8;
    for (int p = 0; p < planks; ++p) {
        const double shade = rng.uniform(0.75, 1.0);
        const int y0 = p * kSize / planks, y1 = (p + 1) * kSize / planks;
        cv::rectangle(image, {0, y0}, {kSize - 1, y1 - 1}, bgr(0.62 * shade, 0.42 * shade, 0.24 * shade),
                      cv::FILLED);
        cv::line(image, {0, y1 - 1}, {kSize - 1, y1 - 1}, bgr(0.25, 0.16, 0.08), 2);
        const int joint = static_cast<int>(rng.uniform(0, kSize));
        cv::line(image, {joint, y0}, {joint, y1 - 1}, bgr(0.25, 0.16, 0.08), 2);
    }
    add_noise(image, rng, 8.0);
    return image;
}

cv::Mat carpet_texture(std::uint64_t seed) {
    Rng rng(seed);
    cv::Mat image(kSize, kSize, CV_8UC3, bgr(0.30, 0.36, 0.48));
    for (int k = 0; k < 60; ++k) {
        const cv::Point c(static_cast<int>(rng.uniform(0, kSize)), static_cast<int>(rng.uniform(0, kSize)));
        cv::circle(image, c, static_cast<int>(rng.uniform(4, 14)), bgr(0.22, 0.27, 0.38), cv::FILLED);
    }
    add_noise(image, rng, 12.0);
    return image;
}

cv::Mat floor_tiles_texture() {
    cv::Mat image(kSize, kSize, CV_8UC3);
    const int tile = kSize / 2;
    for (int ty = 0; ty < 2; ++ty) {
        for (int tx = 0; tx < 2; ++tx) {
            const bool dark = (tx + ty) % 2 == 1;
            cv::rectangle(image, {tx * tile, ty * tile}, {(tx + 1) * tile - 1, (ty + 1) * tile - 1},
                          dark ? bgr(0.35, 0.35, 0.38) : bgr(0.78, 0.78, 0.74), cv::FILLED);
        }
    }
    for (int k = 0; k <= 2; ++k) {
        cv::line(image, {k * tile, 0}, {k * tile, kSize - 1}, bgr(0.2, 0.2, 0.2), 3);
        cv::line(image, {0, k * tile}, {kSize - 1, k * tile}, bgr(0.2, 0.2, 0.2), 3);
    }
    return image;
}

cv::Mat brick_texture(std::uint64_t seed) {
    Rng rng(seed);
    cv::Mat image(kSize, kSize, CV_8UC3, bgr(0.80, 0.78, 0.72));  // mortar
    const int rows = 8, bricks = 4, h = kSize / rows, w = kSize / bricks;
    for (int r = 0; r < rows; ++r) {
        const int offset = (r % 2) * w / 2;
        for (int b = -1; b < bricks; ++b) {
            const double shade = rng.uniform(0.8, 1.05);
            const int x0 = b * w + offset + 3, y0 = r * h + 3;
            cv::rectangle(image, {x0, y0}, {x0 + w - 6, y0 + h - 6},
                          bgr(0.62 * shade, 0.26 * shade, 0.18 * shade), cv::FILLED);
        }
    }
    add_noise(image, rng, 6.0);
    return image;
}

cv::Mat calibration_poster_texture() {
    cv::Mat image(kSize, kSize, CV_8UC3, bgr(0.95, 0.95, 0.92));
    const int square = 32;
    for (int y = 0; y < 4; ++y) {
        for (int x = 0; x < 8; ++x) {
            if ((x + y) % 2 == 0) {
                cv::rectangle(image, {x * square, y * square},
                              {(x + 1) * square - 1, (y + 1) * square - 1}, bgr(0.05, 0.05, 0.08),
                              cv::FILLED);
            }
        }
    }
    cv::circle(image, {64, 192}, 48, bgr(0.85, 0.1, 0.1), cv::FILLED);
    cv::circle(image, {64, 192}, 20, bgr(0.05, 0.05, 0.08), cv::FILLED);
    for (int k = 0; k < 5; ++k) {
        cv::rectangle(image, {136 + 24 * k, 140}, {136 + 24 * k + 11, 244}, bgr(0.1, 0.2, 0.7),
                      cv::FILLED);
    }
    return image;
}

cv::Mat bookshelf_texture(std::uint64_t seed) {
    Rng rng(seed);
    cv::Mat image(kSize, kSize, CV_8UC3, bgr(0.45, 0.30, 0.16));
    const int shelves = 5, h = kSize / shelves;
    for (int s = 0; s < shelves; ++s) {
        int x = 4;
        while (x < kSize - 8) {
            const int width = static_cast<int>(rng.uniform(6, 16));
            const int height = static_cast<int>(rng.uniform(0.6 * h, 0.9 * h));
            const cv::Scalar color = bgr(rng.uniform(0.1, 0.9), rng.uniform(0.1, 0.9), rng.uniform(0.1, 0.9));
            const int x1 = std::min(x + width, kSize - 5);
            cv::rectangle(image, {x, (s + 1) * h - height}, {x1, (s + 1) * h - 4}, color, cv::FILLED);
            x += width + 1;
        }
        cv::rectangle(image, {0, (s + 1) * h - 4}, {kSize - 1, (s + 1) * h - 1}, bgr(0.3, 0.2, 0.1),
                      cv::FILLED);
    }
    return image;
}

}  // namespace nbv::assets
