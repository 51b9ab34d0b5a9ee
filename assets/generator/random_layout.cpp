#include "random_layout.hpp"

#include <algorithm>
#include <cmath>

#include "layout_draw.hpp"

namespace nbv::assets {
namespace {

using Box = Eigen::AlignedBox2d;
using P = Eigen::Vector2d;

/// The corridor's rectangles for a shape; `w` is the corridor's width.
std::vector<Box> corridor_boxes(CorridorShape shape, double w, double area_target, LayoutDraw& d) {
    const double longest = std::min(40.0, 6.0 + area_target / 7.0);
    switch (shape) {
        case CorridorShape::Straight: {  // a third of them over 30 m
            const double l = d.chance(0.35) ? d.length(30.0, 40.0) : d.length(6.0, longest);
            return {Box(P(0, 0), P(l, w))};
        }
        case CorridorShape::L: {
            const double l1 = d.length(6.0, std::min(25.0, longest)), l2 = d.length(6.0, std::min(20.0, longest));
            return {Box(P(0, 0), P(l1, w)), Box(P(l1 - w, 0), P(l1, l2))};
        }
        case CorridorShape::T: {
            const double l1 = d.length(std::max(8.0, 2 * w + 5.0), std::max(8.0, longest));
            const double x = d.length(2.5, l1 - 2.5 - w), l2 = d.length(6.0, std::min(16.0, longest));
            return {Box(P(0, 0), P(l1, w)), Box(P(x, 0), P(x + w, w + l2))};
        }
        case CorridorShape::Loop: {
            const double a = d.length(std::max(10.0, 2 * w + 6.0), std::max(12.0, std::min(24.0, longest)));
            const double b = d.length(2 * w + 3.5, 2 * w + 9.0);
            return {Box(P(0, 0), P(a, w)), Box(P(0, b - w), P(a, b)), Box(P(0, 0), P(w, b)),
                    Box(P(a - w, 0), P(a, b))};
        }
    }
    return {};
}

/// A stretch of a corridor's boundary that is wall (not inside another corridor rectangle),
/// where rooms can be attached: the line `coordinate = at` along the other axis over [s0, s1].
struct Side {
    bool along_x = true;  ///< the side runs along x (at is a y)
    double at = 0.0;
    int outward = 1;  ///< +1: rooms on the side of larger coordinates
    double s0 = 0.0, s1 = 0.0;
};

std::vector<std::pair<double, double>> subtract(std::vector<std::pair<double, double>> spans, double c0, double c1) {
    std::vector<std::pair<double, double>> out;
    for (const auto& [a, b] : spans) {
        if (c1 <= a || c0 >= b) {
            out.emplace_back(a, b);
            continue;
        }
        if (c0 > a) out.emplace_back(a, c0);
        if (c1 < b) out.emplace_back(c1, b);
    }
    return out;
}

std::vector<Side> corridor_sides(const std::vector<Box>& corridor) {
    std::vector<Side> sides;
    for (std::size_t i = 0; i < corridor.size(); ++i) {
        const Box& c = corridor[i];
        for (int k = 0; k < 4; ++k) {
            const bool along_x = k < 2;
            const int axis = along_x ? 1 : 0, other = 1 - axis;
            const double at = (k % 2 == 0) ? c.min()[axis] : c.max()[axis];
            std::vector<std::pair<double, double>> spans{{c.min()[other], c.max()[other]}};
            for (std::size_t j = 0; j < corridor.size(); ++j) {
                const Box& o = corridor[j];
                if (j == i || at < o.min()[axis] - 1e-9 || at > o.max()[axis] + 1e-9) continue;
                spans = subtract(spans, o.min()[other], o.max()[other]);
            }
            for (const auto& [a, b] : spans) {
                if (b - a >= 2.5) sides.push_back({along_x, at, k % 2 == 0 ? -1 : 1, a, b});
            }
        }
    }
    return sides;
}

bool overlaps_any(const Box& box, const std::vector<LayoutSpace>& spaces, double gap) {
    const Box grown(box.min() - P::Constant(gap - 0.01), box.max() + P::Constant(gap - 0.01));
    return std::any_of(spaces.begin(), spaces.end(), [&](const LayoutSpace& s) { return grown.intersects(s.box); });
}

/// A room of width `w` along the side from `pos` and depth `depth` away from the corridor.
Box room_box(const Side& side, double pos, double w, double depth, double t) {
    const double near = side.outward > 0 ? side.at + t : side.at - t - depth;
    return side.along_x ? Box(P(pos, near), P(pos + w, near + depth)) : Box(P(near, pos), P(near + depth, pos + w));
}

/// The door from the corridor into `room` through the side's wall; false where the room's span
/// along the side leaves no place for it.
bool corridor_door(const Side& side, const Box& room, int corridor, int room_index, double t, double ceiling,
                   LayoutDraw& d, LayoutDoor& door) {
    const int other = side.along_x ? 0 : 1;
    door.width_m = d.length(0.8, 1.2);
    door.height_m = d.length(2.0, std::min(2.2, ceiling - 0.15));
    const double margin = door.width_m / 2 + 0.3;
    const double lo = std::max(room.min()[other], side.s0) + margin, hi = std::min(room.max()[other], side.s1) - margin;
    if (hi < lo) return false;
    const double c = d.length(lo, hi);
    const double w0 = side.outward > 0 ? side.at : side.at - t;
    door.space_a = corridor;
    door.space_b = room_index;
    door.wall_along_x = side.along_x;
    door.opening = side.along_x ? Box(P(c - door.width_m / 2, w0), P(c + door.width_m / 2, w0 + t))
                                : Box(P(w0, c - door.width_m / 2), P(w0 + t, c + door.width_m / 2));
    return true;
}

/// A door between two rooms beside each other on one side (a wall of thickness t between them).
void maybe_room_door(const Side& side, const RandomLayout& layout, int a, int b, LayoutDraw& d,
                     std::vector<LayoutDoor>& doors) {
    const Box& ra = layout.spaces[a].box;
    const Box& rb = layout.spaces[b].box;
    const int axis = side.along_x ? 1 : 0;  // the shared wall runs along this axis
    const double lo = std::max(ra.min()[axis], rb.min()[axis]), hi = std::min(ra.max()[axis], rb.max()[axis]);
    if (hi - lo < 1.8 || !d.chance(0.3)) return;
    LayoutDoor door;
    door.space_a = a;
    door.space_b = b;
    door.width_m = d.length(0.8, std::min(1.2, hi - lo - 0.7));
    door.height_m = d.length(2.0, std::min(2.2, layout.ceiling_m - 0.15));
    const double c = d.length(lo + door.width_m / 2 + 0.3, hi - door.width_m / 2 - 0.3);
    const double w0 = ra.max()[1 - axis];
    door.wall_along_x = !side.along_x;
    door.opening = side.along_x ? Box(P(w0, c - door.width_m / 2), P(w0 + layout.wall_thickness_m, c + door.width_m / 2))
                                : Box(P(c - door.width_m / 2, w0), P(c + door.width_m / 2, w0 + layout.wall_thickness_m));
    doors.push_back(door);
}

constexpr int kMinRooms = 3;

int room_count(const RandomLayout& layout) {
    return static_cast<int>(std::count_if(layout.spaces.begin(), layout.spaces.end(),
                                          [](const LayoutSpace& s) { return s.kind != SpaceKind::Corridor; }));
}

/// Rooms along one side, from its start, until the side runs out or the building has its area
/// (and at least kMinRooms rooms).
void fill_side(const Side& side, int corridor, double area_target, bool& hall_wanted, RandomLayout& layout,
               LayoutDraw& d) {
    const double t = layout.wall_thickness_m;
    double pos = side.s0;
    int previous = -1;
    while (pos + 2.5 <= side.s1 && (layout.floor_area_m2() < area_target || room_count(layout) < kMinRooms)) {
        const bool hall = hall_wanted && d.chance(0.5);
        double w = hall ? d.length(9.0, 14.0) : d.length(2.5, 8.0);
        const double depth = hall ? d.length(8.5, 12.0) : d.length(2.5, 7.0);
        w = std::min(w, side.s1 - pos + 2.0);  // the last room may reach past the corridor's end
        Box room = room_box(side, pos, w, depth, t);
        if (overlaps_any(room, layout.spaces, t)) {
            w = std::min(w, side.s1 - pos - t);
            room = room_box(side, pos, w, depth, t);
            if (w < 2.5 || overlaps_any(room, layout.spaces, t)) break;
        }
        LayoutDoor door;
        const int index = static_cast<int>(layout.spaces.size());
        if (!corridor_door(side, room, corridor, index, t, layout.ceiling_m, d, door)) break;
        const std::string name = (hall ? "hall_" : "room_") + std::to_string(index);
        layout.spaces.push_back({name, hall ? SpaceKind::Hall : SpaceKind::Room, room,
                                 d.index(static_cast<int>(layout.wall_colors.size()) - 1) + 1, d.index(4)});
        layout.doors.push_back(door);
        if (hall) hall_wanted = false;
        if (previous >= 0) maybe_room_door(side, layout, previous, index, d, layout.doors);
        previous = index;
        pos += w + t;
        if (d.chance(0.15)) pos += d.length(1.0, 3.0), previous = -1;  // a gap: the outside
    }
}

void choose_start(RandomLayout& layout, LayoutDraw& d) {
    std::vector<int> rooms;
    for (int i = 0; i < static_cast<int>(layout.spaces.size()); ++i) {
        if (layout.spaces[i].kind != SpaceKind::Corridor) rooms.push_back(i);
    }
    const bool in_corridor = rooms.empty() || d.chance(0.25);
    const Box& b = layout.spaces[in_corridor ? 0 : rooms[d.index(static_cast<int>(rooms.size()))]].box;
    const P c = b.center();
    layout.start = {c.x(), c.y(), d.angle()};
}

}  // namespace

RandomLayout make_random_layout(std::uint64_t seed, const RandomLayoutParams& params) {
    LayoutDraw d(seed);
    RandomLayout layout;
    layout.seed = seed;
    const double area_target = d.uniform(params.min_area_m2, params.max_area_m2);
    layout.wall_thickness_m = 0.05 * (2 + d.index(3));
    layout.ceiling_m = d.length(2.3, 3.5);
    layout.floor_thickness_m = d.chance(0.3) ? 0.0 : std::round(d.uniform(0.02, 0.3) * 100.0) / 100.0;
    layout.underside = d.chance(0.2) ? Underside::BasePlate : d.chance(0.2) ? Underside::Beams : Underside::None;
    layout.turn_rad = d.chance(params.turn_probability) ? d.uniform(0.15, 0.65) : 0.0;
    layout.wall_colors.push_back({0.86f, 0.86f, 0.84f});  // the corridor's
    for (int i = 0; i < 6; ++i) layout.wall_colors.push_back(d.pastel());
    const double shape_draw = d.uniform();
    layout.shape = shape_draw < 0.3    ? CorridorShape::Straight
                   : shape_draw < 0.55 ? CorridorShape::L
                   : shape_draw < 0.8  ? CorridorShape::T
                                       : CorridorShape::Loop;
    const double width = d.length(1.1, 3.0);
    const std::vector<Box> corridor = corridor_boxes(layout.shape, width, area_target, d);
    for (std::size_t i = 0; i < corridor.size(); ++i) {
        layout.spaces.push_back({"corridor_" + std::to_string(i), SpaceKind::Corridor, corridor[i], 0, 2});
    }
    std::vector<Side> sides = corridor_sides(corridor);
    d.shuffle(sides);
    bool hall_wanted = d.chance(params.hall_probability);
    for (const Side& side : sides) {
        int owner = 0;  // the corridor rectangle whose edge the side is
        for (int i = 0; i < static_cast<int>(corridor.size()); ++i) {
            const int axis = side.along_x ? 1 : 0, other = 1 - axis;
            const double edge = side.outward > 0 ? corridor[i].max()[axis] : corridor[i].min()[axis];
            if (std::abs(edge - side.at) < 1e-9 && corridor[i].min()[other] <= side.s0 + 1e-9 &&
                corridor[i].max()[other] >= side.s1 - 1e-9) {
                owner = i;
            }
        }
        fill_side(side, owner, area_target, hall_wanted, layout, d);
    }
    furnish(layout, d);
    choose_start(layout, d);
    return layout;
}

Eigen::AlignedBox2d RandomLayout::bounds() const {
    Eigen::AlignedBox2d b;
    for (const LayoutSpace& s : spaces) b.extend(s.box);
    return b;
}

double RandomLayout::floor_area_m2() const {
    double a = 0.0;
    for (const LayoutSpace& s : spaces) a += s.box.volume();
    return a;
}

double RandomLayout::longest_corridor_m() const {
    double l = 0.0;
    for (const LayoutSpace& s : spaces) {
        if (s.kind == SpaceKind::Corridor) l = std::max(l, s.box.sizes().maxCoeff());
    }
    return l;
}

bool RandomLayout::has_hall_wider_than(double range_m) const {
    return std::any_of(spaces.begin(), spaces.end(),
                       [&](const LayoutSpace& s) { return s.kind != SpaceKind::Corridor && s.box.sizes().minCoeff() > range_m; });
}

Pose2 turned_start(const RandomLayout& layout) {
    return Pose2{0.0, 0.0, layout.turn_rad} * layout.start;
}

const char* to_string(SpaceKind kind) {
    switch (kind) {
        case SpaceKind::Corridor: return "corridor";
        case SpaceKind::Room: return "room";
        case SpaceKind::Hall: return "hall";
    }
    return "?";
}

const char* to_string(CorridorShape shape) {
    switch (shape) {
        case CorridorShape::Straight: return "straight";
        case CorridorShape::L: return "L";
        case CorridorShape::T: return "T";
        case CorridorShape::Loop: return "loop";
    }
    return "?";
}

const char* to_string(Underside underside) {
    switch (underside) {
        case Underside::None: return "none";
        case Underside::BasePlate: return "base plate";
        case Underside::Beams: return "beams";
    }
    return "?";
}

}  // namespace nbv::assets
