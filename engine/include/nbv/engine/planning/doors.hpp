#pragma once
// Doors found on the attributed grid (paper, section III.C, FindNewRoom): cells with no low
// obstacle and a high obstacle above (the lintel) between walls on both sides, the walls'
// distance within a width bound. Neighbouring such cells form one door; a DoorSet keeps the
// doors found so far with a flag for those already used, one door width apart at least.
#include <Eigen/Core>
#include <vector>

#include "nbv/engine/planning/attributed_grid.hpp"

namespace nbv {

struct DoorParams {
    double min_width_m = 0.6;
    double max_width_m = 1.3;
    int min_cells = 3;  ///< a door is at least this many lintel cells
    /// The way through is free of low obstacles for this far on both sides (unseen counts free).
    double clear_depth_m = 0.5;
};

struct Door {
    Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< map frame
    double crossing_yaw_rad = 0.0;  ///< direction through the door (either way)
    double width_m = 0.0;
    bool used = false;
    /// The operator refused to cross it: never proposed again, and it does not keep the
    /// exploration from Finished.
    bool refused = false;
};

/// The doors the grid shows now (indirect attributes must be up to date).
std::vector<Door> find_doors(const AttributedGrid& grid, const DoorParams& params = {});
/// The cells within half a door's width plus margin_m of its centre, one entry per grid cell,
/// row-major: a path planner's forbidden mask around doors.
std::vector<std::uint8_t> door_discs(const AttributedGrid& grid, const std::vector<Door>& doors, double margin_m);
/// The cells of the doors' openings (the width plus a cell, 0.2 m deep), one entry per grid
/// cell, row-major: rate_views' opaque mask for doors not crossed yet.
std::vector<std::uint8_t> door_openings(const AttributedGrid& grid, const std::vector<Door>& doors);

class DoorSet {
public:
    DoorSet() = default;
    /// The doors as they were kept (a resumed mission's), flags and all.
    explicit DoorSet(std::vector<Door> doors) : doors_(std::move(doors)) {}
    /// Adds the doors not already known (a known door lies within one door width); returns how
    /// many were new. Known doors take the found geometry (the grid has grown) and keep their
    /// used and refused flags.
    int merge(const std::vector<Door>& found);
    void mark_used(std::size_t index) { doors_.at(index).used = true; }
    void mark_refused(std::size_t index) { doors_.at(index).refused = true; }
    const std::vector<Door>& doors() const { return doors_; }
    /// The index of the nearest unused door to `from` (refused ones left out), or -1.
    int nearest_unused(const Eigen::Vector2d& from) const;

private:
    std::vector<Door> doors_;
};

}  // namespace nbv
