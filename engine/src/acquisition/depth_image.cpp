#include "nbv/engine/acquisition/depth_image.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace nbv {

std::string_view to_string(PointStatus status) {
    switch (status) {
        case PointStatus::Valid: return "valid";
        case PointStatus::NoReturn: return "no_return";
        case PointStatus::OutOfRange: return "out_of_range";
        case PointStatus::MixedReturn: return "mixed_return";
        case PointStatus::RobotBody: return "robot_body";
    }
    return "unknown";
}

DepthImage DepthImage::empty(const RosiGeometry& geometry) {
    DepthImage image;
    image.rows = geometry.lines();
    image.cols = geometry.points_per_line();
    const auto n = static_cast<std::size_t>(image.size());
    image.range_m.assign(n, 0.0f);
    image.remission.assign(n, 0.0f);
    image.alpha_rad.resize(n);
    image.beta_rad.resize(n);
    image.status.assign(n, PointStatus::NoReturn);
    image.max_range_m = geometry.max_range_m;
    image.min_range_m = geometry.min_range_m;
    image.beta_step_rad = geometry.beta_step_rad;
    for (int r = 0; r < image.rows; ++r) {
        for (int c = 0; c < image.cols; ++c) {
            image.alpha_rad[image.index(r, c)] = static_cast<float>(geometry.alpha_rad(c));
            image.beta_rad[image.index(r, c)] = static_cast<float>(geometry.beta_rad(r));
        }
    }
    return image;
}

Eigen::Vector3f DepthImage::point(int i) const {
    return rosi_point(alpha_rad[i], beta_rad[i], range_m[i]).cast<float>();
}

int DepthImage::count(PointStatus s) const {
    return static_cast<int>(std::count(status.begin(), status.end(), s));
}

bool DepthImage::wraps_half_turn() const {
    const double step = beta_step_rad;
    return rows >= 2 && cols >= 1 && step > 0 && std::abs(step * rows - std::numbers::pi) < 0.25 * step;
}

}  // namespace nbv
