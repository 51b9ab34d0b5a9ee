#pragma once
// Keeps an attributed grid in step with a ScanMap: images added since the last update are
// projected incrementally; when any earlier image's pose changed (loop closing), the grid is
// rebuilt from all images at their new poses.
#include <cstdint>
#include <vector>

#include "nbv/engine/planning/attributed_grid.hpp"
#include "nbv/engine/registration/scan_map.hpp"

namespace nbv {

class MapGrid {
public:
    explicit MapGrid(GridConfig config = {}) : grid_(config) {}

    enum class Update { UpToDate, Incremental, Rebuilt };
    /// Brings the grid up to date with `map` (indirect attributes included).
    Update update(const ScanMap& map);

    const AttributedGrid& grid() const { return grid_; }

private:
    AttributedGrid grid_;
    std::uint64_t revision_ = ~std::uint64_t{0};
    std::vector<Eigen::Isometry3d> poses_;  ///< of the images in the grid
};

}  // namespace nbv
