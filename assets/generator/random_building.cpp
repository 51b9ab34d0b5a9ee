#include "random_building.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "procedural_textures.hpp"

namespace nbv::assets {
namespace {

using drivers::WorldMesh;
using Box = Eigen::AlignedBox2d;
using P = Eigen::Vector2d;
using V3 = Eigen::Vector3f;

constexpr double kCell = 0.05;

// Material indices, in the order materials() adds them.
enum Mat : std::uint32_t {
    kWood, kCarpet, kTiles, kConcrete, kCeiling, kSlab, kFurniture, kMetal, kFabric, kCardboard, kShelf,
    kPoster, kWhiteboard, kBrick, kWalls  // kWalls + i: wall colour i
};

void materials(WorldMesh& mesh, const RandomLayout& layout) {
    const std::uint64_t s = layout.seed * 16;
    mesh.materials = {
        {"wood_floor", V3::Ones(), wood_planks_texture(s + 1), {}},
        {"carpet", V3::Ones(), carpet_texture(s + 2), {}},
        {"floor_tiles", V3::Ones(), floor_tiles_texture(), {}},
        {"concrete", {0.60f, 0.60f, 0.58f}, {}, {}},
        {"ceiling", {0.95f, 0.95f, 0.93f}, {}, {}},
        {"slab", {0.50f, 0.50f, 0.48f}, {}, {}},
        {"furniture_wood", {0.55f, 0.38f, 0.22f}, {}, {}},
        {"cabinet_metal", {0.45f, 0.47f, 0.50f}, {}, {}},
        {"chair_fabric", {0.20f, 0.25f, 0.55f}, {}, {}},
        {"cardboard", {0.72f, 0.58f, 0.38f}, {}, {}},
        {"bookshelf", V3::Ones(), bookshelf_texture(s + 3), {}},
        {"poster", V3::Ones(), calibration_poster_texture(), {}},
        {"whiteboard_remission0.85", {0.97f, 0.97f, 0.97f}, {}, 0.85f},
        {"brick", V3::Ones(), brick_texture(s + 4), {}},
    };
    for (std::size_t i = 0; i < layout.wall_colors.size(); ++i) {
        mesh.materials.push_back({"wall_" + std::to_string(i), layout.wall_colors[i], {}, {}});
    }
}

float uv_scale(std::uint32_t m) { return m == kWood ? 0.5f : m == kCarpet || m == kShelf ? 0.6f : m == kBrick ? 0.8f : 1.0f; }

/// A box with corners c +- half along its own axes (turned by yaw), from z0 to z1.
void oriented_box(WorldMesh& mesh, const P& c, const P& half, double yaw, double z0, double z1, std::uint32_t m) {
    const P ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
    auto corner = [&](int sx, int sy, double z) {
        const P p = c + sx * half.x() * ex + sy * half.y() * ey;
        return V3(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(z));
    };
    const float u = uv_scale(m);
    const V3 a = corner(-1, -1, z0), b = corner(1, -1, z0), cc = corner(1, 1, z0), d = corner(-1, 1, z0);
    const V3 e = corner(-1, -1, z1), f = corner(1, -1, z1), g = corner(1, 1, z1), h = corner(-1, 1, z1);
    mesh.add_quad(a, b, f, e, m, u);
    mesh.add_quad(b, cc, g, f, m, u);
    mesh.add_quad(cc, d, h, g, m, u);
    mesh.add_quad(d, a, e, h, m, u);
    mesh.add_quad(e, f, g, h, m, u);
    mesh.add_quad(d, cc, b, a, m, u);
}

void axis_box(WorldMesh& mesh, const Box& b, double z0, double z1, std::uint32_t m) {
    oriented_box(mesh, b.center(), b.sizes() / 2, 0.0, z0, z1, m);
}

void floor_quad(WorldMesh& mesh, const Box& b, float z, std::uint32_t m, bool up) {
    const V3 p0(b.min().x(), b.min().y(), z), p1(b.max().x(), b.min().y(), z), p2(b.max().x(), b.max().y(), z),
        p3(b.min().x(), b.max().y(), z);
    if (up) mesh.add_quad(p0, p1, p2, p3, m, uv_scale(m));
    else mesh.add_quad(p0, p3, p2, p1, m, uv_scale(m));
}

/// The plan on the 5 cm grid: each cell free (the space's index), wall (-2) or outside (-1),
/// and for wall and door cells the colour of the nearest space.
struct Raster {
    P origin;
    int nx = 0, ny = 0;
    std::vector<int> space, colour;
    bool door_cell(int i) const { return space[i] == kDoor; }
    static constexpr int kOutside = -1, kWall = -2, kDoor = -3;
};

Raster rasterise(const RandomLayout& layout) {
    Raster r;
    const double margin = layout.wall_thickness_m + 2 * kCell;
    const Box b = layout.bounds();
    r.origin = ((b.min() - P::Constant(margin)) / kCell).array().floor().matrix() * kCell;
    r.nx = static_cast<int>(std::ceil((b.max().x() + margin - r.origin.x()) / kCell));
    r.ny = static_cast<int>(std::ceil((b.max().y() + margin - r.origin.y()) / kCell));
    r.space.assign(static_cast<std::size_t>(r.nx) * r.ny, Raster::kOutside);
    r.colour.assign(r.space.size(), 0);
    auto mark = [&](const Box& box, int value, bool overwrite) {
        const int x0 = static_cast<int>(std::lround((box.min().x() - r.origin.x()) / kCell));
        const int x1 = static_cast<int>(std::lround((box.max().x() - r.origin.x()) / kCell));
        const int y0 = static_cast<int>(std::lround((box.min().y() - r.origin.y()) / kCell));
        const int y1 = static_cast<int>(std::lround((box.max().y() - r.origin.y()) / kCell));
        for (int y = std::max(0, y0); y < std::min(r.ny, y1); ++y)
            for (int x = std::max(0, x0); x < std::min(r.nx, x1); ++x) {
                int& s = r.space[y * r.nx + x];
                if (overwrite || s == Raster::kOutside) s = value;
            }
    };
    for (std::size_t i = 0; i < layout.spaces.size(); ++i) mark(layout.spaces[i].box, static_cast<int>(i), false);
    // Walls: every other cell within the wall thickness of a free one (Chebyshev).
    const int k = static_cast<int>(std::lround(layout.wall_thickness_m / kCell));
    std::vector<int> grown = r.space;
    for (int y = 0; y < r.ny; ++y)
        for (int x = 0; x < r.nx; ++x) {
            if (r.space[y * r.nx + x] < 0) continue;
            for (int dy = -k; dy <= k; ++dy)
                for (int dx = -k; dx <= k; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx >= 0 && yy >= 0 && xx < r.nx && yy < r.ny && grown[yy * r.nx + xx] == Raster::kOutside)
                        grown[yy * r.nx + xx] = Raster::kWall;
                }
        }
    r.space = grown;
    for (const LayoutDoor& d : layout.doors) mark(d.opening, Raster::kDoor, true);
    // Colours: from each free cell outward, 4-connected, in row-major order (deterministic).
    std::deque<int> queue;
    std::vector<bool> done(r.space.size(), false);
    for (int i = 0; i < static_cast<int>(r.space.size()); ++i) {
        if (r.space[i] >= 0) r.colour[i] = layout.spaces[r.space[i]].wall_material, done[i] = true, queue.push_back(i);
    }
    while (!queue.empty()) {
        const int i = queue.front();
        queue.pop_front();
        const int x = i % r.nx, y = i / r.nx;
        for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
            const int xx = x + dx, yy = y + dy, j = yy * r.nx + xx;
            if (xx < 0 || yy < 0 || xx >= r.nx || yy >= r.ny || done[j] || r.space[j] == Raster::kOutside) continue;
            done[j] = true;
            r.colour[j] = r.colour[i];
            queue.push_back(j);
        }
    }
    return r;
}

/// Wall cells merged into maximal rectangles (greedy, row-major), one box each per colour.
void wall_boxes(WorldMesh& mesh, const Raster& r, double height) {
    std::vector<bool> used(r.space.size(), false);
    auto wall = [&](int x, int y, int c) {
        const int i = y * r.nx + x;
        return r.space[i] == Raster::kWall && !used[i] && r.colour[i] == c;
    };
    for (int y = 0; y < r.ny; ++y)
        for (int x = 0; x < r.nx; ++x) {
            const int i = y * r.nx + x;
            if (r.space[i] != Raster::kWall || used[i]) continue;
            const int c = r.colour[i];
            int x1 = x;
            while (x1 + 1 < r.nx && wall(x1 + 1, y, c)) ++x1;
            int y1 = y;
            for (bool full = true; full && y1 + 1 < r.ny;) {
                for (int xx = x; xx <= x1 && full; ++xx) full = wall(xx, y1 + 1, c);
                if (full) ++y1;
            }
            for (int yy = y; yy <= y1; ++yy)
                for (int xx = x; xx <= x1; ++xx) used[yy * r.nx + xx] = true;
            const Box b(r.origin + P(x, y) * kCell, r.origin + P(x1 + 1, y1 + 1) * kCell);
            axis_box(mesh, b, 0.0, height, kWalls + c);
        }
}

void underside(WorldMesh& mesh, const RandomLayout& layout, const Box& slab) {
    const double bottom = -layout.floor_thickness_m;
    if (layout.floor_thickness_m > 0.0) {  // the slab's sides and bottom; the finishes are its top
        const V3 a(slab.min().x(), slab.min().y(), bottom), b(slab.max().x(), slab.min().y(), bottom),
            c(slab.max().x(), slab.max().y(), bottom), d(slab.min().x(), slab.max().y(), bottom);
        const V3 up(0, 0, static_cast<float>(layout.floor_thickness_m));
        mesh.add_quad(a, b, b + up, a + up, kSlab, 1.0f);
        mesh.add_quad(b, c, c + up, b + up, kSlab, 1.0f);
        mesh.add_quad(c, d, d + up, c + up, kSlab, 1.0f);
        mesh.add_quad(d, a, a + up, d + up, kSlab, 1.0f);
        mesh.add_quad(d, c, b, a, kSlab, 1.0f);
    }
    if (layout.underside == Underside::BasePlate) {
        const Box plate(slab.min() - P::Constant(3.0), slab.max() + P::Constant(3.0));
        axis_box(mesh, plate, bottom - 0.6, bottom - 0.5, kConcrete);
    } else if (layout.underside == Underside::Beams) {
        for (double y = slab.min().y() + 0.5; y + 0.3 < slab.max().y(); y += 3.0) {
            axis_box(mesh, Box(P(slab.min().x(), y), P(slab.max().x(), y + 0.3)), bottom - 0.4, bottom, kConcrete);
        }
    }
}

void furniture(WorldMesh& mesh, const LayoutItem& item) {
    const P half = item.size_m / 2;
    const P ex(std::cos(item.yaw_rad), std::sin(item.yaw_rad)), ey(-ex.y(), ex.x());
    auto legs = [&](double leg, double top, std::uint32_t m) {
        for (int sx : {-1, 1})
            for (int sy : {-1, 1}) {
                const P c = item.centre + sx * (half.x() - 0.03 - leg / 2) * ex + sy * (half.y() - 0.03 - leg / 2) * ey;
                oriented_box(mesh, c, P::Constant(leg / 2), item.yaw_rad, 0.0, top, m);
            }
    };
    switch (item.kind) {
        case ItemKind::Table:
            oriented_box(mesh, item.centre, half, item.yaw_rad, item.height_m - 0.04, item.height_m, kFurniture);
            legs(0.05, item.height_m - 0.04, kFurniture);
            break;
        case ItemKind::Chair:
            oriented_box(mesh, item.centre, half, item.yaw_rad, 0.42, 0.46, kFabric);
            legs(0.04, 0.42, kMetal);
            oriented_box(mesh, item.centre - (half.y() - 0.02) * ey, P(half.x(), 0.02), item.yaw_rad, 0.46,
                         item.height_m, kFabric);
            break;
        case ItemKind::Shelf: oriented_box(mesh, item.centre, half, item.yaw_rad, 0.0, item.height_m, kShelf); break;
        case ItemKind::Box: oriented_box(mesh, item.centre, half, item.yaw_rad, 0.0, item.height_m, kCardboard); break;
    }
}

void panels_and_slants(WorldMesh& mesh, const RandomLayout& layout) {
    for (const LayoutSegment& s : layout.slanted_walls) {
        const P d = s.b - s.a;
        oriented_box(mesh, 0.5 * (s.a + s.b), P(0.5 * d.norm() + 0.5 * layout.wall_thickness_m, 0.5 * layout.wall_thickness_m),
                     std::atan2(d.y(), d.x()), 0.0, layout.ceiling_m, kWalls);
    }
    for (const LayoutPanel& p : layout.panels) {
        const P d = p.b - p.a;
        const P c = 0.5 * (p.a + p.b) + 0.005 * p.normal;
        oriented_box(mesh, c, P(0.5 * d.norm(), 0.005), std::atan2(d.y(), d.x()), p.z0_m, p.z1_m,
                     p.material == 0 ? kPoster : p.material == 1 ? kWhiteboard : kBrick);
    }
}

void turn(WorldMesh& mesh, double yaw) {
    if (yaw == 0.0) return;
    const Eigen::Matrix3f R = Eigen::AngleAxisf(static_cast<float>(yaw), V3::UnitZ()).toRotationMatrix();
    for (V3& v : mesh.vertices) v = R * v;
}

}  // namespace

WorldMesh make_random_building(const RandomLayout& layout) {
    WorldMesh mesh;
    materials(mesh, layout);
    const Raster raster = rasterise(layout);
    wall_boxes(mesh, raster, layout.ceiling_m);
    const std::uint32_t floors[] = {kWood, kCarpet, kTiles, kConcrete};
    const float h = static_cast<float>(layout.ceiling_m);
    for (const LayoutSpace& s : layout.spaces) {
        floor_quad(mesh, s.box, 0.0f, floors[s.floor_material], true);
        floor_quad(mesh, s.box, h, kCeiling, false);
    }
    for (const LayoutDoor& d : layout.doors) {
        floor_quad(mesh, d.opening, 0.0f, kConcrete, true);
        const int i = static_cast<int>(std::lround((d.opening.center().y() - raster.origin.y()) / kCell - 0.5)) * raster.nx +
                      static_cast<int>(std::lround((d.opening.center().x() - raster.origin.x()) / kCell - 0.5));
        axis_box(mesh, d.opening, d.height_m, layout.ceiling_m, kWalls + raster.colour[i]);
    }
    const Box b = layout.bounds();
    underside(mesh, layout, Box(b.min() - P::Constant(layout.wall_thickness_m), b.max() + P::Constant(layout.wall_thickness_m)));
    for (const LayoutItem& item : layout.items) furniture(mesh, item);
    panels_and_slants(mesh, layout);
    turn(mesh, layout.turn_rad);
    return mesh;
}

}  // namespace nbv::assets
