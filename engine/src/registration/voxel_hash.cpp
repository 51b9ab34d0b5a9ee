#include "nbv/engine/registration/voxel_hash.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>

namespace nbv {

std::vector<std::uint32_t> order_by_voxel(const std::vector<Eigen::Vector3f>& points, double cell_m,
                                          std::vector<std::uint64_t>& keys) {
    keys.resize(points.size());
    // Sorting (key, index) pairs in place is cache-friendly, unlike indices compared by key.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> pairs(points.size());
    const double inv = 1.0 / cell_m;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Eigen::Vector3i c = (points[i].cast<double>() * inv).array().floor().cast<int>();
        keys[i] = voxel_key(c);
        pairs[i] = {keys[i], static_cast<std::uint32_t>(i)};
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<std::uint32_t> order(points.size());
    for (std::size_t i = 0; i < pairs.size(); ++i) order[i] = pairs[i].second;
    return order;
}

VoxelHash::VoxelHash(const std::vector<Eigen::Vector3f>& points, double cell_m) : cell_m_(cell_m) {
    std::vector<std::uint64_t> keys;
    order_ = order_by_voxel(points, cell_m, keys);
    std::size_t cells = 0;
    for (std::size_t k = 0; k < order_.size(); ++k) {
        cells += k == 0 || keys[order_[k]] != keys[order_[k - 1]];
    }
    if (cells == 0) return;
    const std::size_t size = std::bit_ceil(std::max<std::size_t>(2 * cells, 16));
    slots_.assign(size, Slot{});
    mask_ = size - 1;
    shift_ = 64 - std::countr_zero(size);
    for (std::uint32_t k = 0; k < order_.size();) {
        std::uint32_t end = k;
        const std::uint64_t key = keys[order_[k]];
        while (end < order_.size() && keys[order_[end]] == key) ++end;
        std::size_t i = slot_of(key);
        while (slots_[i].key != kEmpty) i = (i + 1) & mask_;
        slots_[i] = Slot{key, k, end};
        k = end;
    }
}

bool VoxelHash::is_identity_order() const {
    for (std::size_t k = 0; k < order_.size(); ++k) {
        if (order_[k] != k) return false;
    }
    return true;
}

}  // namespace nbv
