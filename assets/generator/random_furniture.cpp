// Clutter, slanted corner walls and wall panels for the random buildings. Every room keeps its
// centre (a possible start) and the approach to each of its doors clear, except for the items
// placed on purpose beside a door's approach.
#include <algorithm>
#include <cmath>

#include "layout_draw.hpp"

namespace nbv::assets {
namespace {

using Box = Eigen::AlignedBox2d;
using P = Eigen::Vector2d;

constexpr double kApproachDepth_m = 1.2;  ///< kept clear in front of a door, on both sides
constexpr double kApproachSide_m = 0.6;   ///< ... and this much beside its jambs

Box grown(const Box& b, double m) { return Box(b.min() - P::Constant(m), b.max() + P::Constant(m)); }

bool hits(const Box& b, const std::vector<Box>& others) {
    return std::any_of(others.begin(), others.end(), [&](const Box& o) { return b.intersects(o); });
}

/// The floor in front of a door on the side of `space` (empty when the door is not the space's).
Box approach(const LayoutDoor& door, const Box& space) {
    const Box& o = door.opening;
    const int across = door.wall_along_x ? 1 : 0, along = 1 - across;
    Box zone = o;
    zone.min()[along] -= kApproachSide_m;
    zone.max()[along] += kApproachSide_m;
    if (space.min()[across] >= o.max()[across] - 1e-6) {
        zone.min()[across] = o.max()[across];
        zone.max()[across] = o.max()[across] + kApproachDepth_m;
    } else {
        zone.max()[across] = o.min()[across];
        zone.min()[across] = o.min()[across] - kApproachDepth_m;
    }
    return zone;
}

Box footprint(const LayoutItem& item) {
    const double c = std::abs(std::cos(item.yaw_rad)), s = std::abs(std::sin(item.yaw_rad));
    const P half(0.5 * (c * item.size_m.x() + s * item.size_m.y()), 0.5 * (s * item.size_m.x() + c * item.size_m.y()));
    return Box(item.centre - half, item.centre + half);
}

/// What a room must keep clear: its centre and its doors' approaches.
std::vector<Box> keep_clear(const RandomLayout& layout, int space) {
    const Box& b = layout.spaces[space].box;
    std::vector<Box> out{Box(b.center() - P::Constant(0.8), b.center() + P::Constant(0.8))};
    for (const LayoutDoor& door : layout.doors) {
        if (door.space_a == space || door.space_b == space) out.push_back(approach(door, b));
    }
    return out;
}

/// A slanted full-height wall across one corner of a room, where no door is near that corner.
void maybe_slanted_corner(RandomLayout& layout, const Box& room, std::vector<Box>& clear, LayoutDraw& d) {
    if (room.sizes().minCoeff() < 3.5 || !d.chance(0.2)) return;
    const int corner = d.index(4);
    const P c(corner & 1 ? room.max().x() : room.min().x(), corner & 2 ? room.max().y() : room.min().y());
    const P dx(corner & 1 ? -1.0 : 1.0, 0.0), dy(0.0, corner & 2 ? -1.0 : 1.0);
    const double a = d.length(0.8, 1.6), b = d.length(0.8, 1.6);
    const Box cut(c.cwiseMin(c + a * dx + b * dy), c.cwiseMax(c + a * dx + b * dy));
    if (hits(grown(cut, 0.05), clear)) return;
    layout.slanted_walls.push_back({c + a * dx, c + b * dy});
    clear.push_back(cut);
}

/// A poster, whiteboard or brick panel on one of the room's walls, clear of its doors.
void maybe_panel(RandomLayout& layout, const Box& room, const std::vector<Box>& clear, LayoutDraw& d) {
    const int wall = d.index(4);
    const bool along_x = wall < 2;
    const int along = along_x ? 0 : 1, across = 1 - along;
    const double length = room.sizes()[along];
    if (length < 1.4) return;
    const double l = d.length(0.6, std::min(2.0, length - 0.6));
    const double s0 = room.min()[along] + d.length(0.3, length - l - 0.3);
    const double at = wall % 2 == 0 ? room.min()[across] : room.max()[across];
    const double into = wall % 2 == 0 ? 1.0 : -1.0;
    LayoutPanel panel;
    panel.a[along] = s0;
    panel.b[along] = s0 + l;
    panel.a[across] = panel.b[across] = at;
    panel.normal = P::Zero();
    panel.normal[across] = into;
    Box strip(panel.a, panel.b);
    strip.extend(panel.a + 0.1 * panel.normal);
    if (hits(strip, clear)) return;
    panel.z0_m = d.length(0.7, 1.2);
    panel.z1_m = std::min(layout.ceiling_m - 0.1, panel.z0_m + d.length(0.6, 1.0));
    panel.material = d.index(3);
    layout.panels.push_back(panel);
}

LayoutItem random_item(const Box& room, double ceiling, LayoutDraw& d) {
    LayoutItem item;
    const double k = d.uniform();
    item.kind = k < 0.3 ? ItemKind::Table : k < 0.55 ? ItemKind::Chair : k < 0.75 ? ItemKind::Shelf : ItemKind::Box;
    switch (item.kind) {
        case ItemKind::Table:
            item.size_m = {d.length(0.8, 1.8), d.length(0.6, 0.9)};
            item.height_m = d.length(0.7, 0.8);
            item.yaw_rad = d.chance(0.7) ? 0.0 : d.uniform(-0.5, 0.5);
            break;
        case ItemKind::Chair:
            item.size_m = {0.45, 0.45};
            item.height_m = 0.9;
            item.yaw_rad = d.angle();
            break;
        case ItemKind::Shelf:
            item.size_m = {d.length(0.8, 2.0), d.length(0.3, 0.45)};
            item.height_m = std::min(ceiling - 0.1, d.length(1.6, 2.2));
            break;
        case ItemKind::Box:
            item.size_m = {d.length(0.3, 0.8), d.length(0.3, 0.8)};
            item.height_m = d.length(0.3, 0.8);
            item.yaw_rad = d.chance(0.5) ? 0.0 : d.angle();
            break;
    }
    if (item.kind == ItemKind::Shelf) {  // against one of the walls, its back to it
        const int wall = d.index(4);
        const bool along_x = wall < 2;
        const double along = along_x ? d.uniform(room.min().x(), room.max().x()) : d.uniform(room.min().y(), room.max().y());
        const double half = item.size_m.y() / 2 + 0.02;
        if (along_x) {
            item.centre = {along, wall == 0 ? room.min().y() + half : room.max().y() - half};
        } else {
            item.centre = {wall == 2 ? room.min().x() + half : room.max().x() - half, along};
            item.yaw_rad = M_PI / 2;
        }
    } else {
        item.centre = {d.uniform(room.min().x(), room.max().x()), d.uniform(room.min().y(), room.max().y())};
    }
    return item;
}

bool place(RandomLayout& layout, const LayoutItem& item, const Box& room, std::vector<Box>& clear) {
    const Box f = footprint(item);
    const Box inner = grown(room, -0.01);
    if (!inner.contains(f) || hits(grown(f, 0.1), clear)) return false;
    layout.items.push_back(item);
    clear.push_back(grown(f, 0.05));
    return true;
}

/// A table or a box 0.2-0.5 m beside the approach of one of the room's doors.
void maybe_beside_door(RandomLayout& layout, int space, std::vector<Box>& clear, LayoutDraw& d) {
    const Box& room = layout.spaces[space].box;
    for (LayoutDoor& door : layout.doors) {
        if ((door.space_a != space && door.space_b != space) || door.furniture_beside || !d.chance(0.35)) continue;
        const int across = door.wall_along_x ? 1 : 0, along = 1 - across;
        const bool room_above = room.min()[across] >= door.opening.max()[across] - 1e-6;
        LayoutItem item;
        item.kind = d.chance(0.5) ? ItemKind::Table : ItemKind::Box;
        item.size_m = {d.length(0.5, 1.0), d.length(0.4, 0.8)};
        item.height_m = item.kind == ItemKind::Table ? 0.75 : d.length(0.4, 0.9);
        const double gap = d.length(0.2, 0.5), off = d.length(0.05, 0.4);
        const bool right = d.chance(0.5);
        P c;
        c[along] = right ? door.opening.max()[along] + gap + item.size_m.x() / 2
                         : door.opening.min()[along] - gap - item.size_m.x() / 2;
        c[across] = room_above ? door.opening.max()[across] + off + item.size_m.y() / 2
                               : door.opening.min()[across] - off - item.size_m.y() / 2;
        item.centre = c;
        item.yaw_rad = door.wall_along_x ? 0.0 : M_PI / 2;
        std::vector<Box> others;  // everything but this door's own approach
        const Box own = approach(door, room);
        for (const Box& b : clear) {
            if (!b.isApprox(own)) others.push_back(b);
        }
        const Box f = footprint(item);
        if (!grown(room, -0.01).contains(f) || hits(grown(f, 0.05), others)) continue;
        layout.items.push_back(item);
        clear.push_back(grown(f, 0.05));
        door.furniture_beside = true;
    }
}

}  // namespace

void furnish(RandomLayout& layout, LayoutDraw& d) {
    for (int s = 0; s < static_cast<int>(layout.spaces.size()); ++s) {
        const Box room = layout.spaces[s].box;
        std::vector<Box> clear = keep_clear(layout, s);
        if (layout.spaces[s].kind == SpaceKind::Corridor) {
            if (room.sizes().minCoeff() >= 1.8 && d.chance(0.4)) {  // a bench along a wall
                LayoutItem bench{ItemKind::Box, room.center(), {d.length(1.0, 1.8), 0.4}, 0.0, 0.45};
                const bool along_x = room.sizes().x() >= room.sizes().y();
                if (along_x) bench.centre.y() = room.min().y() + 0.22;
                else bench.centre.x() = room.min().x() + 0.22, bench.yaw_rad = M_PI / 2;
                bench.centre[along_x ? 0 : 1] += d.uniform(-0.4, 0.4) * room.sizes()[along_x ? 0 : 1];
                place(layout, bench, room, clear);
            }
            continue;
        }
        maybe_slanted_corner(layout, room, clear, d);
        for (int k = d.index(3); k > 0; --k) maybe_panel(layout, room, clear, d);
        maybe_beside_door(layout, s, clear, d);
        const int wanted = std::min(6, static_cast<int>(std::lround(room.volume() / 7.0)));
        for (int placed = 0, tries = 0; placed < wanted && tries < 40; ++tries) {
            placed += place(layout, random_item(room, layout.ceiling_m, d), room, clear);
        }
    }
}

}  // namespace nbv::assets
