#pragma once
// Independent checks of an alignment: distances from one cloud to another, found through a voxel
// hash (not through the ICP under test).
#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

#include "nbv/engine/registration/surfel_cloud.hpp"
#include "nbv/engine/registration/voxel_hash.hpp"

namespace nbv::testing {

struct AlignmentShare {
    std::vector<float> distances_m;  ///< point-to-plane, of the overlapping points
    int near = 0;     ///< source points whose nearest target surface is within near_m
    int overlap = 0;  ///< source points with any target point within far_m
    double share() const { return overlap ? static_cast<double>(near) / overlap : 0.0; }
    double median_m() {
        if (distances_m.empty()) return 0.0;
        std::nth_element(distances_m.begin(), distances_m.begin() + distances_m.size() / 2, distances_m.end());
        return distances_m[distances_m.size() / 2];
    }
};

/// For each source point moved by T_target_source: the point-to-plane distance to its nearest
/// target surfel within far_m. Doubled walls show as a low share.
inline AlignmentShare share_near_surface(const SurfelCloud& target, const SurfelCloud& source,
                                         const Eigen::Isometry3d& T_target_source, double near_m,
                                         double far_m) {
    const VoxelHash hash(target.points, far_m);
    const Eigen::Isometry3f T = T_target_source.cast<float>();
    AlignmentShare s;
    for (const Eigen::Vector3f& p0 : source.points) {
        const Eigen::Vector3f p = T * p0;
        float best = static_cast<float>(far_m * far_m);
        int nearest = -1;
        hash.for_each_near(p, [&](std::uint32_t j) {
            const float d = (target.points[j] - p).squaredNorm();
            if (d < best) best = d, nearest = static_cast<int>(j);
        });
        if (nearest < 0) continue;
        ++s.overlap;
        const float plane = std::abs(target.normals[nearest].dot(p - target.points[nearest]));
        if (plane <= near_m) ++s.near;
        s.distances_m.push_back(plane);
    }
    return s;
}

enum class SurfaceKind { FloorAndCeiling, Walls };

/// The source surfels whose normal, moved by T_target_source, lies within 25 deg of vertical
/// (floor and ceiling) or of horizontal (walls): to check each kind of surface on its own.
inline SurfelCloud surfaces_of_kind(const SurfelCloud& source, const Eigen::Isometry3d& T_target_source,
                                    SurfaceKind kind) {
    SurfelCloud part;
    for (std::size_t k = 0; k < source.size(); ++k) {
        const double nz = std::abs((T_target_source.linear() * source.normals[k].cast<double>()).z());
        const bool keep = kind == SurfaceKind::FloorAndCeiling ? nz > 0.906 : nz < 0.423;
        if (keep) part.push_back(source.points[k], source.normals[k], 0.0f, Eigen::Vector3f::Zero(), 1.0f);
    }
    return part;
}

}  // namespace nbv::testing
