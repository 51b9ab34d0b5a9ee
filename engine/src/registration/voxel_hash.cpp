#include "nbv/engine/registration/voxel_hash.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace nbv {

Eigen::Vector3i voxel_cell(const Eigen::Vector3f& p, double cell_m) {
    return (p.cast<double>() / cell_m).array().floor().cast<int>();
}

// 21 bits per axis, offset so that negative cells map to distinct keys.
std::uint64_t voxel_key(const Eigen::Vector3i& c) {
    constexpr std::int64_t offset = 1 << 20;
    const auto part = [](int v) {
        return static_cast<std::uint64_t>((static_cast<std::int64_t>(v) + offset) & 0x1FFFFF);
    };
    return (part(c.x()) << 42) | (part(c.y()) << 21) | part(c.z());
}

std::vector<std::uint32_t> order_by_voxel(const std::vector<Eigen::Vector3f>& points, double cell_m,
                                          std::vector<std::uint64_t>& keys) {
    keys.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) keys[i] = voxel_key(voxel_cell(points[i], cell_m));
    std::vector<std::uint32_t> order(points.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
    });
    return order;
}

VoxelHash::VoxelHash(const std::vector<Eigen::Vector3f>& points, double cell_m) : cell_m_(cell_m) {
    std::vector<std::uint64_t> keys;
    order_ = order_by_voxel(points, cell_m, keys);
    cells_.reserve(points.size());
    for (std::uint32_t k = 0; k < order_.size();) {
        std::uint32_t end = k;
        while (end < order_.size() && keys[order_[end]] == keys[order_[k]]) ++end;
        cells_.emplace(keys[order_[k]], std::make_pair(k, end));
        k = end;
    }
}

}  // namespace nbv
