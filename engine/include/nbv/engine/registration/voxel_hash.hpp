#pragma once
// Grid-based pairing (paper, section II.C): the target's surfels sorted into a hash of cubic
// cells; a query looks at the 27 cells around it, never at the whole cloud. The table is flat
// (open addressing, linear probing): a lookup is a multiply, a shift and usually one probe.
#include <Eigen/Core>
#include <cstdint>
#include <utility>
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

    /// Range [begin, end) of positions in order() of one cell's points.
    struct Range {
        std::uint32_t begin, end;
    };
    /// The ranges of the non-empty cells among the 27 around `cell`; returns how many were
    /// written to `out`.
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

    /// Calls visit(index) for every point in the 3 x 3 x 3 cells around p.
    template <typename Visit>
    void for_each_near(const Eigen::Vector3f& p, Visit&& visit) const {
        Range ranges[27];
        const int n = ranges_near(voxel_cell(p, cell_m_), ranges);
        for (int r = 0; r < n; ++r) {
            for (std::uint32_t k = ranges[r].begin; k < ranges[r].end; ++k) visit(order_[k]);
        }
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

/// The 27 cell ranges around the last queried point's cell, looked up again only when the cell
/// changes: queries in cell order (consecutive surfels of a sorted cloud) mostly reuse them.
class NearCellCache {
public:
    explicit NearCellCache(const VoxelHash& hash) : hash_(hash) {}
    /// The ranges around p's cell; valid until the next call.
    std::pair<const VoxelHash::Range*, int> ranges(const Eigen::Vector3f& p) {
        const Eigen::Vector3i cell = voxel_cell(p, hash_.cell_m());
        if (count_ < 0 || cell != cell_) cell_ = cell, count_ = hash_.ranges_near(cell, ranges_);
        return {ranges_, count_};
    }

private:
    const VoxelHash& hash_;
    VoxelHash::Range ranges_[27];
    int count_ = -1;
    Eigen::Vector3i cell_ = Eigen::Vector3i::Zero();
};

}  // namespace nbv
