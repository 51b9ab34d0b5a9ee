#pragma once
// Grid-based pairing (paper, section II.C): the target's surfels sorted into a hash of cubic
// cells; a query looks at the 27 cells around it, never at the whole cloud. The table is flat
// (open addressing, linear probing): a lookup is a multiply, a shift and usually one probe.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace nbv {

/// Cell of p in a grid of cubes of side cell_m.
inline Eigen::Vector3i voxel_cell(const Eigen::Vector3f& p, double cell_m) {
    return (p.cast<double>() / cell_m).array().floor().cast<int>();
}

/// The cell's 63-bit key: 21 bits per axis, offset so that negative cells map to distinct keys.
inline std::uint64_t voxel_key(const Eigen::Vector3i& c) {
    constexpr std::int64_t offset = 1 << 20;
    const auto part = [](int v) {
        return static_cast<std::uint64_t>((static_cast<std::int64_t>(v) + offset) & 0x1FFFFF);
    };
    return (part(c.x()) << 42) | (part(c.y()) << 21) | part(c.z());
}

/// Indices of `points` ordered by voxel key (ties by index), with the key of every point.
std::vector<std::uint32_t> order_by_voxel(const std::vector<Eigen::Vector3f>& points, double cell_m,
                                          std::vector<std::uint64_t>& keys);

class VoxelHash {
public:
    VoxelHash() = default;
    VoxelHash(const std::vector<Eigen::Vector3f>& points, double cell_m);

    double cell_m() const { return cell_m_; }
    /// Point indices sorted by cell: a cloud permuted by this order makes every cell's points
    /// contiguous (see is_identity_order()).
    const std::vector<std::uint32_t>& order() const { return order_; }
    bool is_identity_order() const;

    /// Calls visit(index) for every point in the 3 x 3 x 3 cells around p.
    template <typename Visit>
    void for_each_near(const Eigen::Vector3f& p, Visit&& visit) const {
        for_each_range_near(p, [&](std::uint32_t begin, std::uint32_t end) {
            for (std::uint32_t k = begin; k < end; ++k) visit(order_[k]);
        });
    }
    /// Calls visit(begin, end) with each non-empty cell's range of positions in order().
    template <typename Visit>
    void for_each_range_near(const Eigen::Vector3f& p, Visit&& visit) const {
        if (slots_.empty()) return;
        const Eigen::Vector3i c = voxel_cell(p, cell_m_);
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dz = -1; dz <= 1; ++dz) {
                    const Slot* s = find(voxel_key(c + Eigen::Vector3i(dx, dy, dz)));
                    if (s) visit(s->begin, s->end);
                }
            }
        }
    }

    /// Ranges (begin, end) of positions in order() of the non-empty cells among the 27 around
    /// `cell`; returns how many were written to `out`. Callers that query many points of one
    /// cell can keep the answer.
    struct Range {
        std::uint32_t begin, end;
    };
    int ranges_near(const Eigen::Vector3i& cell, Range (&out)[27]) const {
        int n = 0;
        if (slots_.empty()) return 0;
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dz = -1; dz <= 1; ++dz) {
                    const Slot* s = find(voxel_key(cell + Eigen::Vector3i(dx, dy, dz)));
                    if (s) out[n++] = {s->begin, s->end};
                }
            }
        }
        return n;
    }

private:
    struct Slot {
        std::uint64_t key = kEmpty;
        std::uint32_t begin = 0, end = 0;
    };
    static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // never a voxel_key (63 bits)

    std::size_t slot_of(std::uint64_t key) const {
        return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
    }
    const Slot* find(std::uint64_t key) const {
        for (std::size_t i = slot_of(key);; i = (i + 1) & mask_) {
            const Slot& s = slots_[i];
            if (s.key == key) return &s;
            if (s.key == kEmpty) return nullptr;
        }
    }

    double cell_m_ = 1.0;
    std::vector<std::uint32_t> order_;  ///< point indices sorted by cell
    std::vector<Slot> slots_;           ///< power-of-two size, at most half full
    std::size_t mask_ = 0;
    int shift_ = 64;
};

}  // namespace nbv
