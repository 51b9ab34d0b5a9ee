#pragma once
// Where the floor of a world is: the surface the robot stands on, not the mesh's lowest point
// (most models have a floor slab with thickness, a base plate or geometry below the floor).
//
// Under a start position: the lowest horizontal surface on the vertical through it with at least
// `headroom_m` free above it (the slab's bottom, a base plate or beams below have the slab just
// above them; the floor has the room). Without a start, or where the vertical meets no such
// surface: the level with the largest upward-facing horizontal area within `search_above_lowest_m`
// of the lowest point; where the mesh has no horizontal surface at all (walls only): the lowest
// point.
#include <Eigen/Core>
#include <optional>

#include "nbv/drivers/world/world_mesh.hpp"

namespace nbv::drivers {

enum class FloorSource { Given, UnderStart, LargestLevel, LowestPoint };

struct FloorEstimate {
    float z_m = 0.0f;
    FloorSource source = FloorSource::LowestPoint;
};

struct FloorParams {
    double headroom_m = 1.0;             ///< free height the robot needs above its floor
    double search_above_lowest_m = 1.5;  ///< the largest-level search's band
};

FloorEstimate find_floor(const WorldMesh& world, const std::optional<Eigen::Vector2d>& start_xy,
                         const FloorParams& params = {});

const char* to_string(FloorSource source);

}  // namespace nbv::drivers
