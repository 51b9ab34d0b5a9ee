#include "nbv/engine/acquisition/rosi_calibration.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "nbv/engine/math/nelder_mead.hpp"
#include "nbv/engine/math/random.hpp"

namespace nbv {
namespace {

struct Value {
    const RosiLine* line;
    int j;
};

std::vector<Value> usable_values(const std::vector<RosiLine>& lines, const RosiCalibrationParams& params) {
    std::vector<Value> all;
    for (const RosiLine& line : lines) {
        for (int j = 0; j < static_cast<int>(line.range_m.size()); ++j) {
            const float d = line.range_m[j];
            if (std::isfinite(d) && d >= params.min_range_m && d <= params.max_range_m) all.push_back({&line, j});
        }
    }
    if (static_cast<int>(all.size()) <= params.max_points) return all;
    std::vector<Value> some;
    const double stride = static_cast<double>(all.size()) / params.max_points;
    for (int k = 0; k < params.max_points; ++k) some.push_back(all[static_cast<std::size_t>(k * stride)]);
    return some;
}

std::vector<Eigen::Vector3d> points_of(const std::vector<Value>& values, const LmsSweep& sweep, const RosiMount& mount) {
    std::vector<Eigen::Vector3d> out(values.size());
    for (std::size_t k = 0; k < values.size(); ++k) {
        const RosiLine& l = *values[k].line;
        const int j = values[k].j;
        out[k] = mounted_point(mount, sweep.first_angle_rad + j * sweep.step_rad, l.axis_rad.at(j), l.range_m[j]);
    }
    return out;
}

/// The largest planes by RANSAC, each as the indices of its points.
std::vector<std::vector<int>> find_planes(const std::vector<Eigen::Vector3d>& p, const RosiCalibrationParams& params) {
    std::vector<std::vector<int>> planes;
    std::vector<int> left(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) left[k] = static_cast<int>(k);
    Rng rng(params.seed);
    const auto min_size = static_cast<std::size_t>(params.min_plane_share * p.size());
    while (static_cast<int>(planes.size()) < params.max_planes && left.size() >= std::max<std::size_t>(min_size, 3)) {
        std::vector<int> best;
        for (int t = 0; t < params.ransac_tries; ++t) {
            const auto pick = [&] { return left[static_cast<std::size_t>(rng.uniform() * left.size()) % left.size()]; };
            const Eigen::Vector3d a = p[pick()], b = p[pick()], c = p[pick()];
            const Eigen::Vector3d n = (b - a).cross(c - a);
            if (n.norm() < 1e-6) continue;
            const Eigen::Vector3d u = n.normalized();
            std::vector<int> inliers;
            for (int k : left) {
                if (std::abs(u.dot(p[k] - a)) < params.plane_inlier_m) inliers.push_back(k);
            }
            if (inliers.size() > best.size()) best = std::move(inliers);
        }
        if (best.size() < std::max<std::size_t>(min_size, 3)) break;
        std::vector<int> rest;
        std::set_difference(left.begin(), left.end(), best.begin(), best.end(), std::back_inserter(rest));
        left = std::move(rest);
        planes.push_back(std::move(best));
    }
    return planes;
}

/// The mean squared distance of the planes' points to each plane's best fit.
double plane_residual(const std::vector<Eigen::Vector3d>& p, const std::vector<std::vector<int>>& planes) {
    double sum = 0.0;
    std::size_t count = 0;
    for (const std::vector<int>& plane : planes) {
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (int k : plane) mean += p[k];
        mean /= static_cast<double>(plane.size());
        Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
        for (int k : plane) scatter += (p[k] - mean) * (p[k] - mean).transpose();
        sum += Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter, Eigen::EigenvaluesOnly).eigenvalues()(0);
        count += plane.size();
    }
    return count ? sum / count : 0.0;
}

RosiMount with_errors(RosiMount mount, const Eigen::VectorXd& x) {
    mount.alpha_zero_rad = x(0), mount.tilt_rad = x(1), mount.offset_x_m = x(2), mount.offset_y_m = x(3);
    return mount;
}

}  // namespace

const char* to_string(RosiCalibrationOutcome outcome) {
    switch (outcome) {
        case RosiCalibrationOutcome::Calibrated: return "calibrated";
        case RosiCalibrationOutcome::NotAFullTurn: return "not a full turn";
        case RosiCalibrationOutcome::TooFewPlanes: return "too few planes";
    }
    return "?";
}

RosiCalibration calibrate_rosi_mount(const std::vector<RosiLine>& lines, const LmsSweep& sweep,
                                     const RosiMount& initial, const RosiCalibrationParams& params) {
    RosiCalibration out;
    out.mount = initial;
    double lo = 0.0, hi = 0.0;
    bool first = true;
    for (const RosiLine& line : lines) {
        for (double a : line.axis_rad) {
            lo = first ? a : std::min(lo, a), hi = first ? a : std::max(hi, a);
            first = false;
        }
    }
    out.turn_rad = hi - lo;
    if (out.turn_rad < 2.0 * std::numbers::pi - 1e-6) {
        out.outcome = RosiCalibrationOutcome::NotAFullTurn;
        return out;
    }
    const std::vector<Value> values = usable_values(lines, params);
    RosiMount mount = initial;
    std::vector<std::vector<int>> planes;
    for (int round = 0; round < params.rounds; ++round) {
        planes = find_planes(points_of(values, sweep, mount), params);
        if (planes.size() < 2) {
            out.outcome = RosiCalibrationOutcome::TooFewPlanes;
            out.planes = static_cast<int>(planes.size());
            return out;
        }
        const auto f = [&](const Eigen::VectorXd& x) {
            return plane_residual(points_of(values, sweep, with_errors(mount, x)), planes);
        };
        Eigen::VectorXd x0(4), step(4);
        x0 << mount.alpha_zero_rad, mount.tilt_rad, mount.offset_x_m, mount.offset_y_m;
        step << 0.005, 0.005, 0.005, 0.005;  // rad and m: about a centimetre at 2 m either way
        NelderMeadParams nm;
        nm.max_evaluations = 600;
        nm.value_tolerance = 1e-14;
        const NelderMeadResult r = nelder_mead(f, x0, step, nm);
        mount = with_errors(mount, r.x);
        out.planes = static_cast<int>(planes.size());
        out.points = 0;
        for (const std::vector<int>& plane : planes) out.points += static_cast<int>(plane.size());
        out.rms_after_m = std::sqrt(r.value);
    }
    // Before and after on the same planes, those the fitted mount found.
    out.rms_before_m = std::sqrt(plane_residual(points_of(values, sweep, initial), planes));
    out.mount = mount;
    out.outcome = RosiCalibrationOutcome::Calibrated;
    return out;
}

}  // namespace nbv
