#include "nbv/engine/registration/point_normals.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "nbv/engine/math/median.hpp"
#include "nbv/engine/registration/voxel_hash.hpp"

namespace nbv {

namespace {

// First and second moments of the points in one cell, relative to the cell's corner.
struct CellMoments {
    double count = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
};

// The plane fitted to a neighbourhood: its covariance's eigen decomposition.
struct LocalPlane {
    Eigen::Vector3d eigenvalues;  // ascending
    Eigen::Vector3d normal;       // the smallest eigenvalue's eigenvector
};

// The points' moments summed per cell of 2/3 radius once; a point's neighbourhood is the
// 3 x 3 x 3 cells around it, which reach about one radius from it.
class Neighbourhoods {
public:
    Neighbourhoods(const std::vector<Eigen::Vector3f>& points, const NormalEstimationParams& params)
        : params_(params), cell_m_(params.radius_m * 2.0 / 3.0) {
        if (!(params.radius_m > 0) || params.min_neighbours < 3) {
            throw std::invalid_argument("normals: radius_m must be positive, min_neighbours >= 3");
        }
        std::vector<std::uint64_t> keys;
        const std::vector<std::uint32_t> order = order_by_voxel(points, cell_m_, keys);
        cells_.reserve(points.size() / 4 + 1);
        for (std::uint32_t i : order) {
            const Eigen::Vector3i c = voxel_cell(points[i], cell_m_);
            const Eigen::Vector3d d = points[i].cast<double>() - c.cast<double>() * cell_m_;
            CellMoments& m = cells_[keys[i]];
            m.count += 1, m.sum += d, m.outer += d * d.transpose();
        }
    }

    // The plane of p's neighbourhood; none where it holds fewer than min_neighbours points or
    // no clear plane (surface variation above max_surface_variation). The same for every point
    // of p's cell: plane_of_cell(cell(p)).
    std::optional<LocalPlane> plane(const Eigen::Vector3f& p) const { return plane_of_cell(cell(p)); }
    Eigen::Vector3i cell(const Eigen::Vector3f& p) const { return voxel_cell(p, cell_m_); }

    std::optional<LocalPlane> plane_of_cell(const Eigen::Vector3i& c) const {
        // Moments of the block relative to the corner of p's cell.
        double count = 0;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto it = cells_.find(voxel_key(c + Eigen::Vector3i(dx, dy, dz)));
                    if (it == cells_.end()) continue;
                    const CellMoments& m = it->second;
                    const Eigen::Vector3d shift = Eigen::Vector3d(dx, dy, dz) * cell_m_;
                    count += m.count;
                    sum += m.sum + m.count * shift;
                    outer += m.outer + m.sum * shift.transpose() + shift * m.sum.transpose() +
                             m.count * shift * shift.transpose();
                }
            }
        }
        if (count < params_.min_neighbours) return std::nullopt;
        const Eigen::Vector3d mean = sum / count;
        const Eigen::Matrix3d cov = outer / count - mean * mean.transpose();
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
        const double total = eig.eigenvalues().sum();
        if (!(total > 0) || eig.eigenvalues()(0) / total > params_.max_surface_variation) return std::nullopt;
        return LocalPlane{eig.eigenvalues(), eig.eigenvectors().col(0)};
    }

private:
    NormalEstimationParams params_;
    double cell_m_;
    std::unordered_map<std::uint64_t, CellMoments> cells_;
};

}  // namespace

std::vector<Eigen::Vector3f> estimate_normals(const std::vector<Eigen::Vector3f>& points,
                                              const Eigen::Vector3f& viewpoint,
                                              const NormalEstimationParams& params) {
    const Neighbourhoods neighbourhoods(points, params);
    std::vector<Eigen::Vector3f> normals(points.size(), Eigen::Vector3f::Zero());
    // A cell's points share their neighbourhood: its plane is fitted once.
    std::unordered_map<std::uint64_t, std::optional<Eigen::Vector3f>> cell_normals;
    cell_normals.reserve(points.size() / 4 + 1);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Eigen::Vector3i c = neighbourhoods.cell(points[i]);
        auto [it, fresh] = cell_normals.try_emplace(voxel_key(c));
        if (fresh) {
            if (const std::optional<LocalPlane> plane = neighbourhoods.plane_of_cell(c)) it->second = plane->normal.cast<float>();
        }
        if (!it->second) continue;
        Eigen::Vector3f n = *it->second;
        if (n.dot(viewpoint - points[i]) < 0) n = -n;
        normals[i] = n;
    }
    return normals;
}

double surface_noise_m(const std::vector<Eigen::Vector3f>& points, const NormalEstimationParams& params) {
    // A sample of about kNoiseSample points (every k-th), and the neighbourhoods of every
    // kNoiseStride-th of those: the median of thousands of neighbourhoods is as good as that of
    // all of them, at a tenth of the cost of an image's normals.
    constexpr std::size_t kNoiseSample = 16384, kNoiseStride = 4;
    const std::size_t step = std::max<std::size_t>(1, points.size() / kNoiseSample);
    std::vector<Eigen::Vector3f> sample;
    sample.reserve(points.size() / step + 1);
    for (std::size_t i = 0; i < points.size(); i += step) {
        if (points[i].allFinite()) sample.push_back(points[i]);
    }
    const Neighbourhoods neighbourhoods(sample, params);
    std::vector<double> variances;
    variances.reserve(sample.size() / kNoiseStride + 1);
    for (std::size_t i = 0; i < sample.size(); i += kNoiseStride) {
        const std::optional<LocalPlane> plane = neighbourhoods.plane(sample[i]);
        if (plane) variances.push_back(std::max(plane->eigenvalues(0), 0.0));
    }
    return variances.empty() ? 0.0 : std::sqrt(upper_median(std::move(variances)));
}

SurfelCloud surfels_from_points(const std::vector<Eigen::Vector3f>& points,
                                const std::vector<Eigen::Vector3f>& normals,
                                const std::vector<float>& remission,
                                const std::vector<Eigen::Vector3f>& colors,
                                const Eigen::Vector3f& viewpoint,
                                const NormalEstimationParams& params) {
    if ((!normals.empty() && normals.size() != points.size()) ||
        (!remission.empty() && remission.size() != points.size()) ||
        (!colors.empty() && colors.size() != points.size())) {
        throw std::invalid_argument("surfels_from_points: normals, remission or colors of another size");
    }
    const std::vector<Eigen::Vector3f> n =
        normals.empty() ? estimate_normals(points, viewpoint, params) : normals;
    SurfelCloud cloud;
    cloud.reserve(points.size());
    cloud.noise_m = surface_noise_m(points, params);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const float length = n[i].norm();
        if (!(length > 0.5f) || !points[i].allFinite()) continue;
        Eigen::Vector3f unit = n[i] / length;
        if (unit.dot(viewpoint - points[i]) < 0) unit = -unit;
        const float r = remission.empty() ? 0.5f : remission[i];
        cloud.push_back(points[i], unit, r, colors.empty() ? Eigen::Vector3f::Constant(r) : colors[i], 1.0f);
    }
    return cloud;
}

}  // namespace nbv
