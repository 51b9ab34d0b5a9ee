#pragma once
// Grid-based pairing (paper, section II.C): the target's surfels sorted into a hash of cubic
// cells; a query looks at the 27 cells around it, never at the whole cloud.
#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace nbv {

class VoxelHash {
public:
    VoxelHash() = default;
    VoxelHash(const std::vector<Eigen::Vector3f>& points, double cell_m);

    double cell_m() const { return cell_m_; }
    /// Calls visit(index) for every point in the 3 x 3 x 3 cells around p.
    template <typename Visit>
    void for_each_near(const Eigen::Vector3f& p, Visit&& visit) const {
        const Eigen::Vector3i c = cell_of(p);
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
                    if (it == cells_.end()) continue;
                    for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
                        visit(order_[k]);
                    }
                }
            }
        }
    }

    Eigen::Vector3i cell_of(const Eigen::Vector3f& p) const;
    static std::uint64_t key(const Eigen::Vector3i& cell);

private:
    double cell_m_ = 1.0;
    std::vector<std::uint32_t> order_;  ///< point indices sorted by cell
    std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;
};

}  // namespace nbv
