#pragma once
// Grid-based pairing (paper, section II.C): the target's surfels sorted into a hash of cubic
// cells; a query looks at the 27 cells around it, never at the whole cloud.
#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace nbv {

/// Cell of p in a grid of cubes of side cell_m, and its 63-bit key (21 bits per axis).
Eigen::Vector3i voxel_cell(const Eigen::Vector3f& p, double cell_m);
std::uint64_t voxel_key(const Eigen::Vector3i& cell);

/// Indices of `points` ordered by voxel key (ties by index), with the key of every point.
std::vector<std::uint32_t> order_by_voxel(const std::vector<Eigen::Vector3f>& points, double cell_m,
                                          std::vector<std::uint64_t>& keys);

class VoxelHash {
public:
    VoxelHash() = default;
    VoxelHash(const std::vector<Eigen::Vector3f>& points, double cell_m);

    double cell_m() const { return cell_m_; }
    /// Calls visit(index) for every point in the 3 x 3 x 3 cells around p.
    template <typename Visit>
    void for_each_near(const Eigen::Vector3f& p, Visit&& visit) const {
        const Eigen::Vector3i c = voxel_cell(p, cell_m_);
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto it = cells_.find(voxel_key(c + Eigen::Vector3i(dx, dy, dz)));
                    if (it == cells_.end()) continue;
                    for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
                        visit(order_[k]);
                    }
                }
            }
        }
    }

private:
    double cell_m_ = 1.0;
    std::vector<std::uint32_t> order_;  ///< point indices sorted by cell
    std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;
};

}  // namespace nbv
