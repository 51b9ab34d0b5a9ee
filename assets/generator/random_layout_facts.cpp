// What the suite reports of a random building (random_building.hpp: layout_facts).
#include <cmath>

#include "random_building.hpp"

namespace nbv::assets {
namespace {

/// Lengths to the millimetre (the plan's are multiples of 5 cm; this drops the float noise).
double mm(double v) { return std::round(v * 1000.0) / 1000.0; }

nlohmann::json box_json(const Eigen::AlignedBox2d& b) {
    return {mm(b.min().x()), mm(b.min().y()), mm(b.max().x()), mm(b.max().y())};
}

}  // namespace

nlohmann::json layout_facts(const RandomLayout& layout) {
    nlohmann::json spaces = nlohmann::json::array(), doors = nlohmann::json::array();
    for (const LayoutSpace& s : layout.spaces) {
        spaces.push_back({{"name", s.name}, {"kind", to_string(s.kind)}, {"box_m", box_json(s.box)}});
    }
    bool beside = false;
    double narrowest = 10.0;
    for (const LayoutDoor& d : layout.doors) {
        beside = beside || d.furniture_beside;
        narrowest = std::min(narrowest, d.width_m);
        doors.push_back({{"between", {layout.spaces[d.space_a].name, layout.spaces[d.space_b].name}},
                         {"width_m", mm(d.width_m)}, {"height_m", mm(d.height_m)}, {"opening_m", box_json(d.opening)},
                         {"furniture_beside", d.furniture_beside}});
    }
    const Pose2 start = turned_start(layout);
    return {{"generator", "nbv random building"},
            {"version", 1},
            {"seed", layout.seed},
            {"frame", "plan coordinates before the turn; start after it"},
            {"corridor", to_string(layout.shape)},
            {"floor_area_m2", mm(layout.floor_area_m2())},
            {"wall_thickness_m", mm(layout.wall_thickness_m)},
            {"ceiling_m", mm(layout.ceiling_m)},
            {"floor", {{"top_z_m", 0.0}, {"slab_thickness_m", layout.floor_thickness_m},
                       {"underside", to_string(layout.underside)}}},
            {"turn_deg", layout.turn_rad * 180.0 / M_PI},
            {"start", {{"x", start.x_m}, {"y", start.y_m}, {"yaw_deg", start.yaw_rad * 180.0 / M_PI}}},
            {"cases", {{"floor_slab", layout.floor_thickness_m > 0.0 || layout.underside != Underside::None},
                       {"furniture_beside_door", beside},
                       {"narrowest_door_m", mm(narrowest)},
                       {"hall_wider_than_range", layout.has_hall_wider_than(8.0)},
                       {"corridor_over_30m", layout.longest_corridor_m() > 30.0},
                       {"slanted_walls", !layout.slanted_walls.empty()},
                       {"turned", layout.turn_rad != 0.0}}},
            {"spaces", spaces},
            {"doors", doors},
            {"items", layout.items.size()}};
}

}  // namespace nbv::assets
