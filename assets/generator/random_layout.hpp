#pragma once
// Seeded random indoor buildings for the exploration suite: the floor plan as plain data.
//
// A building is a corridor skeleton (straight, L, T or a loop around a block of rooms) with rooms
// along its sides, each with a door to the corridor, some with a second door to the room beside
// it; now and then an open-plan hall wider than the scanner's 8 m range. Rooms hold clutter
// (tables and chairs on legs, shelves, boxes), some doors have furniture beside their approach,
// some rooms have a slanted wall across a corner, and some buildings are turned about the
// vertical so that no wall runs along the grid's axes. The floor is a slab (0-0.3 m thick, its
// top at z = 0), sometimes on a base plate or with beams below it, so that the mesh's lowest
// point is not the floor.
//
// Every length is a multiple of 5 cm before the turn. The same seed gives the same plan, with
// any standard library (nbv::Rng draws its own numbers).
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "nbv/engine/math/pose2.hpp"

namespace nbv::assets {

enum class SpaceKind { Corridor, Room, Hall };
enum class CorridorShape { Straight, L, T, Loop };
enum class Underside { None, BasePlate, Beams };
enum class ItemKind { Table, Chair, Shelf, Box };

/// A free rectangle of floor (before the building's turn). Corridors may be several rectangles.
struct LayoutSpace {
    std::string name;
    SpaceKind kind = SpaceKind::Room;
    Eigen::AlignedBox2d box;
    int wall_material = 0;   ///< index into RandomLayout::wall_colors
    int floor_material = 0;  ///< 0 wood, 1 carpet, 2 tiles, 3 concrete
};

/// An opening through the wall between two spaces, with a lintel above it.
struct LayoutDoor {
    int space_a = 0, space_b = 0;
    Eigen::AlignedBox2d opening;  ///< the hole through the wall, width x wall thickness
    bool wall_along_x = true;     ///< the wall runs along x (the door is crossed along y)
    double width_m = 0.9;
    double height_m = 2.0;
    bool furniture_beside = false;  ///< an item within 0.5 m of the approach
};

/// A piece of furniture: a footprint rectangle turned by yaw about its centre.
struct LayoutItem {
    ItemKind kind = ItemKind::Box;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    Eigen::Vector2d size_m = Eigen::Vector2d::Constant(0.5);  ///< along its own x and y
    double yaw_rad = 0.0;
    double height_m = 0.75;
};

/// A full-height wall between two points (a slanted wall across a room's corner).
struct LayoutSegment {
    Eigen::Vector2d a, b;
};

/// A picture on a wall: a rectangle a few millimetres proud of the wall's face.
struct LayoutPanel {
    Eigen::Vector2d a, b;  ///< its ends on the wall's face
    Eigen::Vector2d normal;  ///< into the room
    double z0_m = 1.0, z1_m = 1.9;
    int material = 0;  ///< 0 poster, 1 whiteboard, 2 brick
};

struct RandomLayout {
    std::uint64_t seed = 0;
    CorridorShape shape = CorridorShape::Straight;
    std::vector<LayoutSpace> spaces;
    std::vector<LayoutDoor> doors;
    std::vector<LayoutItem> items;
    std::vector<LayoutSegment> slanted_walls;
    std::vector<LayoutPanel> panels;
    std::vector<Eigen::Vector3f> wall_colors;
    double wall_thickness_m = 0.1;
    double ceiling_m = 2.6;
    double floor_thickness_m = 0.0;  ///< the slab under z = 0 (0: a plane)
    Underside underside = Underside::None;
    double turn_rad = 0.0;  ///< the whole building turned about z through the origin
    Pose2 start;            ///< a free start pose in the first room (before the turn)

    Eigen::AlignedBox2d bounds() const;  ///< of the spaces, before the turn
    double floor_area_m2() const;        ///< of the spaces (corridor overlaps counted once each)
    double longest_corridor_m() const;   ///< the longest corridor rectangle's length
    bool has_hall_wider_than(double range_m) const;
};

struct RandomLayoutParams {
    double min_area_m2 = 60.0;   ///< each building draws its target floor area in this range
    double max_area_m2 = 320.0;
    double hall_probability = 0.3;
    double turn_probability = 0.2;
};

RandomLayout make_random_layout(std::uint64_t seed, const RandomLayoutParams& params = {});

/// The start pose after the building's turn, in the world frame the mesh is written in.
Pose2 turned_start(const RandomLayout& layout);

const char* to_string(SpaceKind kind);
const char* to_string(CorridorShape shape);
const char* to_string(Underside underside);

}  // namespace nbv::assets
