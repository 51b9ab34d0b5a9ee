#pragma once
// The mesh of a random building (random_layout.hpp): walls rasterised on the plan's 5 cm grid
// and merged into boxes (each half of a wall in the colour of the space it faces), lintels over
// the doors, a floor finish per space on a slab whose top is z = 0, ceilings, furniture, panels,
// the base plate or beams under the slab, and the building's turn. Z up, metres.
#include <nlohmann/json.hpp>

#include "nbv/drivers/world/world_mesh.hpp"
#include "random_layout.hpp"

namespace nbv::assets {

drivers::WorldMesh make_random_building(const RandomLayout& layout);

/// What the suite reports of a world: its seed, shape, size, floor, doors, spaces and start, with
/// the flags of the hard cases (slab, furniture beside a door, hall wider than the range, corridor
/// over 30 m, slanted walls, turned). The start is in the world frame (after the turn).
nlohmann::json layout_facts(const RandomLayout& layout);

}  // namespace nbv::assets
