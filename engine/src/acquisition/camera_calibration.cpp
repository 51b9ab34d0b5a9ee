#include "nbv/engine/acquisition/camera_calibration.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "nbv/engine/acquisition/colorize.hpp"
#include "nbv/engine/math/nelder_mead.hpp"

namespace nbv {
namespace {

struct VisiblePoints {
    std::vector<Eigen::Vector3d> p_scanner;
    std::vector<double> remission;
    const GrayImage* image = nullptr;
};

// Running sums of the NCC of (remission, intensity) pairs.
struct NccSums {
    double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    void add(double x, double y) {
        n += 1, sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y;
    }
    double ncc() const {
        if (n < 3) return 0.0;
        const double cov = sxy - sx * sy / n;
        const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n;
        if (vx <= 1e-12 || vy <= 1e-12) return 0.0;
        return cov / std::sqrt(vx * vy);
    }
};

double ncc_of(const std::vector<VisiblePoints>& sets, const PinholeCamera& camera,
              const Eigen::Isometry3d& T_scanner_camera, int* used) {
    const Eigen::Isometry3d T_camera_scanner = T_scanner_camera.inverse();
    NccSums sums;
    for (const VisiblePoints& set : sets) {
        for (std::size_t k = 0; k < set.p_scanner.size(); ++k) {
            const auto px = camera.project(T_camera_scanner * set.p_scanner[k]);
            if (!px) continue;
            sums.add(set.remission[k], set.image->bilinear(px->x(), px->y()));
        }
    }
    if (used) *used = static_cast<int>(sums.n);
    return sums.ncc();
}

std::vector<VisiblePoints> visible_sets(const std::vector<CalibrationView>& views,
                                        const std::vector<GrayImage>& images,
                                        const PinholeCamera& camera,
                                        const Eigen::Isometry3d& T_scanner_camera) {
    std::vector<VisiblePoints> sets(views.size());
    for (std::size_t i = 0; i < views.size(); ++i) {
        const std::vector<std::uint8_t> visible =
            camera_visibility(views[i].mesh, camera, T_scanner_camera);
        sets[i].image = &images[i];
        for (std::size_t v = 0; v < visible.size(); ++v) {
            if (!visible[v]) continue;
            sets[i].p_scanner.push_back(views[i].mesh.vertices[v].cast<double>());
            sets[i].remission.push_back(views[i].mesh.remission[v]);
        }
    }
    return sets;
}

// x = (translation [m], rotation vector [rad]) applied to `base` in the scanner frame.
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& base, const Eigen::VectorXd& x) {
    Eigen::Isometry3d T = base;
    const Eigen::Vector3d w = x.tail<3>();
    const double angle = w.norm();
    if (angle > 0.0) T.linear() = Eigen::AngleAxisd(angle, w / angle) * base.linear();
    T.translation() = base.translation() + x.head<3>();
    return T;
}

/// The result's NCC on the unblurred images, its points, and its sigma from the NCC's curvature
/// there (camera_calibration.hpp).
void measure_result(const std::vector<CalibrationView>& views, const PinholeCamera& camera, CameraCalibrationResult& r) {
    std::vector<GrayImage> images;
    for (const auto& view : views) images.push_back(view.image);
    const std::vector<VisiblePoints> sets = visible_sets(views, images, camera, r.T_scanner_camera);
    r.ncc_final = ncc_of(sets, camera, r.T_scanner_camera, &r.points_used);
    if (r.points_used < 10) return;
    const auto f = [&](const Eigen::VectorXd& x) { return ncc_of(sets, camera, perturbed(r.T_scanner_camera, x), nullptr); };
    // Steps of about a pixel's worth at a few metres: 2 mm, 0.05 deg.
    const Eigen::Matrix<double, 6, 1> h = (Eigen::Matrix<double, 6, 1>() << 0.002, 0.002, 0.002, 0.00087, 0.00087, 0.00087).finished();
    Eigen::Matrix<double, 6, 6> H;
    const double f0 = r.ncc_final;
    for (int i = 0; i < 6; ++i) {
        for (int j = i; j < 6; ++j) {
            Eigen::VectorXd a = Eigen::VectorXd::Zero(6), b = a;
            a[i] += h[i], b[j] += h[j];
            H(i, j) = i == j ? (f(a) - 2.0 * f0 + f(-a)) / (h[i] * h[i])
                             : (f(a + b) - f(a - b) - f(b - a) + f(-a - b)) / (4.0 * h[i] * h[j]);
            H(j, i) = H(i, j);
        }
    }
    const double se = (1.0 - f0 * f0) / std::sqrt(static_cast<double>(r.points_used) - 1.0);
    // In units where a rotation is its displacement at 1 m, so directions compare.
    const Eigen::Matrix<double, 6, 6> curvature = -H;  // rad and m alike at 1 m
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(curvature);
    const double least = eig.eigenvalues()[0];
    r.weakest_direction = eig.eigenvectors().col(0);
    r.weakest_sigma = least > 0 ? std::sqrt(2.0 * se / least) : std::numeric_limits<double>::infinity();
    if (least <= 0) return;
    const Eigen::Matrix<double, 6, 6> covariance = 2.0 * se * curvature.inverse();
    for (int i = 0; i < 6; ++i) r.sigma[i] = std::sqrt(std::max(0.0, covariance(i, i)));
}

}  // namespace

GrayImage gaussian_blur(const GrayImage& image, double sigma_px) {
    if (sigma_px <= 0.0) return image;
    const int radius = static_cast<int>(std::ceil(3.0 * sigma_px));
    std::vector<float> kernel(2 * radius + 1);
    float total = 0.0f;
    for (int k = -radius; k <= radius; ++k) {
        kernel[k + radius] = static_cast<float>(std::exp(-0.5 * k * k / (sigma_px * sigma_px)));
        total += kernel[k + radius];
    }
    for (float& k : kernel) k /= total;
    auto pass = [&](const GrayImage& in, bool horizontal) {
        GrayImage out = in;
        for (int y = 0; y < in.height; ++y) {
            for (int x = 0; x < in.width; ++x) {
                float sum = 0.0f;
                for (int k = -radius; k <= radius; ++k) {
                    const int xx = horizontal ? std::clamp(x + k, 0, in.width - 1) : x;
                    const int yy = horizontal ? y : std::clamp(y + k, 0, in.height - 1);
                    sum += kernel[k + radius] * in.at(xx, yy);
                }
                out.value[y * in.width + x] = sum;
            }
        }
        return out;
    };
    return pass(pass(image, true), false);
}

double remission_intensity_ncc(const std::vector<CalibrationView>& views,
                               const PinholeCamera& camera,
                               const Eigen::Isometry3d& T_scanner_camera, int* points_used) {
    std::vector<GrayImage> images;
    for (const auto& view : views) images.push_back(view.image);
    return ncc_of(visible_sets(views, images, camera, T_scanner_camera), camera, T_scanner_camera,
                  points_used);
}

CameraCalibrationResult calibrate_camera(const std::vector<CalibrationView>& views,
                                         const PinholeCamera& camera,
                                         const Eigen::Isometry3d& T_scanner_camera_guess,
                                         const CameraCalibrationParams& params) {
    CameraCalibrationResult result;
    result.T_scanner_camera = T_scanner_camera_guess;
    result.ncc_initial = remission_intensity_ncc(views, camera, T_scanner_camera_guess);
    result.converged = true;
    double step_m = params.initial_step_m, step_rad = params.initial_step_rad;
    for (double sigma : params.blur_sigmas_px) {
        std::vector<GrayImage> images;
        for (const auto& view : views) images.push_back(gaussian_blur(view.image, sigma));
        const std::vector<VisiblePoints> sets =
            visible_sets(views, images, camera, result.T_scanner_camera);
        const Eigen::Isometry3d base = result.T_scanner_camera;
        auto cost = [&](const Eigen::VectorXd& x) {
            return -ncc_of(sets, camera, perturbed(base, x), nullptr);
        };
        Eigen::VectorXd step(6);
        step << step_m, step_m, step_m, step_rad, step_rad, step_rad;
        const NelderMeadResult nm =
            nelder_mead(cost, Eigen::VectorXd::Zero(6), step,
                        {params.max_evaluations_per_level, params.ncc_tolerance});
        result.T_scanner_camera = perturbed(base, nm.x);
        result.evaluations += nm.evaluations;
        result.converged = result.converged && nm.converged;
        step_m *= 0.5, step_rad *= 0.5;  // each level starts closer to the optimum
    }
    measure_result(views, camera, result);
    return result;
}

}  // namespace nbv
