#pragma once
// Freiburg 52's plain corridor as the seed-1 exploration first met it (`station explore --world
// Freiburg52.dae --add-floor --ceiling 2.6 --start 3,7,0 --seed 1`): the images the mission had
// before its first corridor image (the first room's ring and two views, the ring at the
// corridor's west end), simulated at their true poses and merged, and that corridor image. The
// corridor runs along the map's x; nothing along it but a few door jambs, one material.
#include <Eigen/Geometry>

#include "nbv/engine/registration/surfel_cloud.hpp"

namespace nbv::testing {

struct CorridorScene {
    SurfelCloud model;   ///< the earlier images merged at their true poses (map frame, 5 cm)
    SurfelCloud source;  ///< the corridor image, in its scanner frame
    Eigen::Isometry3d T_map_source = Eigen::Isometry3d::Identity();  ///< its true pose
};

/// Simulated once per process (about 4 s).
const CorridorScene& freiburg_corridor_scene();

/// The seed-2 exploration's first corridor image 6 m along it, facing north-east (65 deg)
/// toward the doors on its north side, against the six images its mission registered it to:
/// the first room's ring, the ring at the corridor's west end and one view there.
const CorridorScene& freiburg_corridor_scene_facing_north_east();

}  // namespace nbv::testing
