#include "nbv/engine/planning/map_grid.hpp"

namespace nbv {

MapGrid::Update MapGrid::update(const ScanMap& map) {
    if (map.revision() == revision_) return Update::UpToDate;
    bool moved = map.size() < poses_.size();
    for (std::size_t i = 0; !moved && i < poses_.size(); ++i) {
        moved = map.scan(static_cast<int>(i)).T_map_scan.matrix() != poses_[i].matrix();
    }
    const std::size_t first = moved ? 0 : poses_.size();
    if (moved) {
        grid_.clear();
        poses_.clear();
    }
    for (std::size_t i = first; i < map.size(); ++i) {
        const MappedScan& s = map.scan(static_cast<int>(i));
        grid_.add_points(s.cloud.points, s.T_map_scan);
        poses_.push_back(s.T_map_scan);
    }
    grid_.update_indirect();
    revision_ = map.revision();
    return moved ? Update::Rebuilt : Update::Incremental;
}

}  // namespace nbv
