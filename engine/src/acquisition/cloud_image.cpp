#include "nbv/engine/acquisition/cloud_image.hpp"

#include <cmath>
#include <stdexcept>

namespace nbv {

DepthImage cloud_image(const std::vector<Eigen::Vector3f>& points, const std::vector<float>& remission,
                       const RosiGeometry& geometry, CloudImageReport* report) {
    if (!remission.empty() && remission.size() != points.size()) {
        throw std::invalid_argument("cloud_image: one remission per point, or none");
    }
    DepthImage image = DepthImage::empty(geometry);
    CloudImageReport r;
    r.points = static_cast<int>(points.size());
    const double alpha0 = geometry.alpha_rad(0) - 0.5 * geometry.alpha_step_rad;  // the cone's rim
    for (std::size_t k = 0; k < points.size(); ++k) {
        const Eigen::Vector3d q = points[k].cast<double>();
        const double range = q.norm();
        if (!std::isfinite(range) || range < geometry.min_range_m || range > geometry.max_range_m) {
            ++r.out_of_range;
            continue;
        }
        if (q.z() < 0) {
            ++r.behind;
            continue;
        }
        // (x, y) = cos(alpha) (cos beta, sin beta) with beta in [0, pi): alpha past 90 deg where
        // the point lies on the other side of the axis.
        const double rho = std::hypot(q.x(), q.y());
        double beta = std::atan2(q.y(), q.x()), alpha = std::atan2(q.z(), rho);
        if (beta < 0 || beta >= M_PI) beta = beta < 0 ? beta + M_PI : beta - M_PI, alpha = M_PI - alpha;
        int row = static_cast<int>(std::lround(beta / geometry.beta_step_rad));
        if (row >= image.rows) row -= image.rows, beta -= M_PI, alpha = M_PI - alpha;  // the half turn's seam
        const int col = static_cast<int>(std::floor((alpha - alpha0) / geometry.alpha_step_rad));
        if (row < 0 || row >= image.rows || col < 0 || col >= image.cols) {
            ++r.out_of_range;  // outside the cone
            continue;
        }
        const int i = image.index(row, col);
        if (image.status[i] == PointStatus::Valid && image.range_m[i] <= range) continue;  // the nearer stays
        r.cells += image.status[i] != PointStatus::Valid;
        image.status[i] = PointStatus::Valid;
        image.range_m[i] = static_cast<float>(range);
        image.alpha_rad[i] = static_cast<float>(alpha), image.beta_rad[i] = static_cast<float>(beta);
        image.remission[i] = remission.empty() ? 0.0f : remission[k];
    }
    if (report) *report = r;
    return image;
}

}  // namespace nbv
