#include "remission_gradients.hpp"

#include <Eigen/Dense>
#include <algorithm>

#include "nbv/engine/math/parallel.hpp"

namespace nbv {

namespace {
constexpr int kGradientChunks = 8;  // each surfel's gradient is its own: any split gives the same
}  // namespace

std::vector<Eigen::Vector3f> remission_gradients(const SurfelCloud& cloud, const VoxelHash& hash,
                                                 double radius, double min_f, double noise_quantile,
                                                 int threads) {
    std::vector<Eigen::Vector3f> gradients(cloud.size(), Eigen::Vector3f::Zero());
    std::vector<float> explained(cloud.size(), 0.0f);
    std::vector<float> variance(cloud.size(), -1.0f);  ///< about the fit; < 0: too few neighbours
    const float radius_sq = static_cast<float>(radius * radius);
    parallel_chunks(cloud.size(), kGradientChunks, threads, [&](int, std::size_t begin, std::size_t end) {
    NearCellCache near(hash);  // the cloud is sorted by the hash's cells
    for (std::size_t j = begin; j < end; ++j) {
        const Eigen::Vector3f& q = cloud.points[j];
        const Eigen::Vector3f& n = cloud.normals[j];
        const Eigen::Matrix3f P = Eigen::Matrix3f::Identity() - n * n.transpose();
        Eigen::Matrix3f A = Eigen::Matrix3f::Zero();
        Eigen::Vector3f b = Eigen::Vector3f::Zero();
        float sum_sq = 0.0f;  // of the remission differences
        int count = 0;
        const auto [ranges, cells] = near.ranges(q);
        for (int r = 0; r < cells; ++r) {
            for (std::uint32_t k = ranges[r].begin; k < ranges[r].end; ++k) {
                if (k == j || (cloud.points[k] - q).squaredNorm() > radius_sq) continue;
                const Eigen::Vector3f o = P * (cloud.points[k] - q);
                A += o * o.transpose();
                const float dr = cloud.remission[k] - cloud.remission[j];
                b += o * dr;
                sum_sq += dr * dr;
                ++count;
            }
        }
        if (count < 3) continue;
        A += n * n.transpose() * A.trace() + Eigen::Matrix3f::Identity() * 1e-6f;
        const Eigen::Vector3f d = P * A.ldlt().solve(b);
        gradients[j] = d;
        if (min_f <= 0 || count < 4) continue;
        // The fit dr = d . o: its explained sum of squares and residual variance.
        explained[j] = std::max(0.0f, d.dot(b));
        variance[j] = std::max(sum_sq - explained[j], 0.0f) / static_cast<float>(count - 3);
    }
    });
    if (min_f <= 0) return gradients;
    std::vector<float> fitted;
    fitted.reserve(cloud.size());
    for (float v : variance) {
        if (v >= 0) fitted.push_back(v);
    }
    if (fitted.empty()) return std::vector<Eigen::Vector3f>(cloud.size(), Eigen::Vector3f::Zero());
    const std::size_t k = std::min(fitted.size() - 1, static_cast<std::size_t>(noise_quantile * fitted.size()));
    std::nth_element(fitted.begin(), fitted.begin() + static_cast<std::ptrdiff_t>(k), fitted.end());
    const float noise = std::max(fitted[k], 1e-12f);
    for (std::size_t j = 0; j < cloud.size(); ++j) {
        const float f = variance[j] >= 0 ? (explained[j] / 2.0f) / noise : 0.0f;
        const float shrink = f > 0 ? 1.0f - static_cast<float>(min_f) / f : 0.0f;
        gradients[j] = shrink > 0 ? Eigen::Vector3f(shrink * gradients[j]) : Eigen::Vector3f::Zero();
    }
    return gradients;
}

}  // namespace nbv
