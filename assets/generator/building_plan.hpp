#pragma once
// The built-in building: the paper's experiment (section IV), three rooms and one connecting
// corridor. Rooms are under 8 m across (the scanner's range), the corridor is longer; doors are
// 0.9 m wide and 2.0 m high with wall above them; the ceiling is 2.6 m high. Furniture and
// textured surfaces give the camera and the remission something to see.
// Coordinates in metres, Z up, floor at z = 0.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "nbv/drivers/world/world_mesh.hpp"

namespace nbv::assets {

struct Space {
    std::string name;
    bool is_room = true;  ///< false: the corridor
    Eigen::AlignedBox2d floor;
};

struct Door {
    std::string between;          ///< "room_a-corridor"
    Eigen::Vector2d centre;
    double width_m = 0.9;
    double height_m = 2.0;
    bool wall_along_x = true;     ///< the wall the door is in runs along x
};

struct BuildingPlan {
    std::vector<Space> spaces;
    std::vector<Door> doors;
    double ceiling_m = 2.6;
    double wall_thickness_m = 0.1;
};

BuildingPlan builtin_building_plan();

/// The building's mesh, with materials and procedural textures (seeded, reproducible).
drivers::WorldMesh make_builtin_building(const BuildingPlan& plan);

}  // namespace nbv::assets
