#include "nbv/engine/registration/point_normals.hpp"

#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <unordered_map>

#include "nbv/engine/registration/voxel_hash.hpp"

namespace nbv {

namespace {

// First and second moments of the points in one cell, relative to the cell's corner.
struct CellMoments {
    double count = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
};

}  // namespace

std::vector<Eigen::Vector3f> estimate_normals(const std::vector<Eigen::Vector3f>& points,
                                              const Eigen::Vector3f& viewpoint,
                                              const NormalEstimationParams& params) {
    if (!(params.radius_m > 0) || params.min_neighbours < 3) {
        throw std::invalid_argument("normals: radius_m must be positive, min_neighbours >= 3");
    }
    // Cells of 2/3 radius: the 3 x 3 x 3 cells around a point reach about one radius from it.
    const double cell_m = params.radius_m * 2.0 / 3.0;
    std::vector<std::uint64_t> keys;
    const std::vector<std::uint32_t> order = order_by_voxel(points, cell_m, keys);
    std::unordered_map<std::uint64_t, CellMoments> cells;
    cells.reserve(points.size() / 4 + 1);
    for (std::uint32_t i : order) {
        const Eigen::Vector3i c = voxel_cell(points[i], cell_m);
        const Eigen::Vector3d d = points[i].cast<double>() - c.cast<double>() * cell_m;
        CellMoments& m = cells[keys[i]];
        m.count += 1, m.sum += d, m.outer += d * d.transpose();
    }
    std::vector<Eigen::Vector3f> normals(points.size(), Eigen::Vector3f::Zero());
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Eigen::Vector3i c = voxel_cell(points[i], cell_m);
        // Moments of the block relative to the corner of p's cell.
        double count = 0;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto it = cells.find(voxel_key(c + Eigen::Vector3i(dx, dy, dz)));
                    if (it == cells.end()) continue;
                    const CellMoments& m = it->second;
                    const Eigen::Vector3d shift = Eigen::Vector3d(dx, dy, dz) * cell_m;
                    count += m.count;
                    sum += m.sum + m.count * shift;
                    outer += m.outer + m.sum * shift.transpose() + shift * m.sum.transpose() +
                             m.count * shift * shift.transpose();
                }
            }
        }
        if (count < params.min_neighbours) continue;
        const Eigen::Vector3d mean = sum / count;
        const Eigen::Matrix3d cov = outer / count - mean * mean.transpose();
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
        const double total = eig.eigenvalues().sum();
        if (!(total > 0) || eig.eigenvalues()(0) / total > params.max_surface_variation) continue;
        Eigen::Vector3f n = eig.eigenvectors().col(0).cast<float>();
        if (n.dot(viewpoint - points[i]) < 0) n = -n;
        normals[i] = n;
    }
    return normals;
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
