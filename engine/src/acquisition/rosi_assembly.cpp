#include "nbv/engine/acquisition/rosi_assembly.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace nbv {
namespace {


/// An angle's difference brought into [-pi, pi] (differences here stay within a few turns).
double wrap(double angle) {
    while (angle > kPi) angle -= 2.0 * kPi;
    while (angle < -kPi) angle += 2.0 * kPi;
    return angle;
}

/// The angles (alpha, beta) of `p` for DepthImage::point nearest the cell's nominal ones: a point
/// has two, (a, b) and (pi - a, b + pi).
void cell_angles(const Eigen::Vector3d& p, double alpha_nominal, double beta_nominal, float& alpha, float& beta) {
    const double a1 = std::atan2(p.z(), std::hypot(p.x(), p.y()));
    const double b1 = std::atan2(p.y(), p.x());
    const double a2 = kPi - a1, b2 = b1 + kPi;
    bool first = alpha_nominal < kPi / 2;
    if (std::abs(alpha_nominal - kPi / 2) < 0.1) {
        // Near the axis: by both angles, beta weighted by how much the point depends on it.
        const double w = std::cos(alpha_nominal);
        const auto sq = [](double x) { return x * x; };
        first = sq(a1 - alpha_nominal) + sq(w * wrap(b1 - beta_nominal)) <=
                sq(a2 - alpha_nominal) + sq(w * wrap(b2 - beta_nominal));
    }
    alpha = static_cast<float>(first ? a1 : a2);
    beta = static_cast<float>(beta_nominal + wrap((first ? b1 : b2) - beta_nominal));
}

/// The mounted point of a value whose LMS angle's cosine and sine (alpha zero added) are known.
Eigen::Vector3d mounted(const RosiMount& mount, double cos_a, double sin_a, double axis_rad, double range_m) {
    const double u = cos_a * range_m, w = sin_a * range_m;
    // The tilt about the frame's x, then the mirror's offset, then the unit's turn about z.
    const double x = u + mount.offset_x_m, y = -w * std::sin(mount.tilt_rad) + mount.offset_y_m;
    const double z = w * std::cos(mount.tilt_rad) + mount.offset_z_m;
    const double b = axis_rad - mount.beta_zero_rad, cb = std::cos(b), sb = std::sin(b);
    return {cb * x - sb * y, sb * x + cb * y, z};
}

}  // namespace

Eigen::Vector3d mounted_point(const RosiMount& mount, double lms_angle_rad, double axis_rad, double range_m) {
    const double a = lms_angle_rad + mount.alpha_zero_rad;
    return mounted(mount, std::cos(a), std::sin(a), axis_rad, range_m);
}

LmsSweep LmsSweep::for_geometry(const RosiGeometry& geometry) {
    LmsSweep s;
    s.first_angle_rad = kPi / 2.0 - geometry.cone_rad / 2.0;
    s.step_rad = geometry.alpha_step_rad;
    s.values = geometry.points_per_line() + 1;
    return s;
}

DepthImage assemble_rosi_image(const std::vector<RosiLine>& lines, const RosiGeometry& geometry,
                               const RosiMount& mount, RosiAssemblyReport* report) {
    const LmsSweep sweep = LmsSweep::for_geometry(geometry);
    for (const RosiLine& line : lines) {
        if (static_cast<int>(line.range_m.size()) != sweep.values || line.axis_rad.size() != line.range_m.size() ||
            (!line.remission.empty() && line.remission.size() != line.range_m.size())) {
            throw std::invalid_argument("RoSi assembly: a line of " + std::to_string(line.range_m.size()) +
                                        " values, the sweep has " + std::to_string(sweep.values));
        }
    }
    DepthImage image = DepthImage::empty(geometry);
    RosiAssemblyReport out;
    std::vector<double> cos_a(sweep.values), sin_a(sweep.values);
    for (int j = 0; j < sweep.values; ++j) {
        cos_a[j] = std::cos(sweep.first_angle_rad + j * sweep.step_rad + mount.alpha_zero_rad);
        sin_a[j] = std::sin(sweep.first_angle_rad + j * sweep.step_rad + mount.alpha_zero_rad);
    }
    const double step = geometry.beta_step_rad;
    for (int r = 0; r < image.rows; ++r) {
        const double beta_row = geometry.beta_rad(r);
        // The line turned nearest this row's beta, modulo a half turn.
        int best = -1;
        double best_offset = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < lines.size(); ++k) {
            const double mid = lines[k].mid_axis_rad() - mount.beta_zero_rad;
            const double offset = std::remainder(mid - beta_row, kPi);
            if (std::abs(offset) < std::abs(best_offset)) best = static_cast<int>(k), best_offset = offset;
        }
        if (best < 0 || std::abs(best_offset) > step) {
            ++out.rows_missing;
            continue;
        }
        ++out.lines_used;
        out.max_row_offset_rad = std::max(out.max_row_offset_rad, std::abs(best_offset));
        const RosiLine& line = lines[best];
        const double mid = line.mid_axis_rad() - mount.beta_zero_rad;
        // The second half turn sees the first one's directions with the line reversed.
        const bool flipped = std::lround((mid - best_offset - beta_row) / kPi) % 2 != 0;
        for (int c = 0; c < image.cols; ++c) {
            const int j = flipped ? sweep.values - 1 - c : c;
            const float range = line.range_m[j];
            const int i = image.index(r, c);
            if (!std::isfinite(range)) continue;  // stays NoReturn
            const Eigen::Vector3d p = mounted(mount, cos_a[j], sin_a[j], line.axis_rad[j], range);
            cell_angles(p, image.alpha_rad[i], image.beta_rad[i], image.alpha_rad[i], image.beta_rad[i]);
            image.range_m[i] = static_cast<float>(p.norm());
            image.remission[i] = line.remission.empty() ? 0.0f : line.remission[j];
            image.status[i] = PointStatus::Valid;
        }
    }
    if (report) *report = out;
    return image;
}

}  // namespace nbv
