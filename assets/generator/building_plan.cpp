#include "building_plan.hpp"

#include <map>

#include "procedural_textures.hpp"

namespace nbv::assets {
namespace {

using drivers::Material;
using drivers::WorldMesh;
using V3 = Eigen::Vector3f;

struct Builder {
    WorldMesh mesh;
    std::map<std::string, std::uint32_t> material_index;
    std::map<std::string, float> uv_per_m;

    void material(const std::string& name, V3 rgb, cv::Mat texture = {}, float texture_m = 1.0f) {
        material_index[name] = static_cast<std::uint32_t>(mesh.materials.size());
        uv_per_m[name] = 1.0f / texture_m;
        mesh.materials.push_back(
            {name, rgb, texture, drivers::remission_from_material_name(name)});
    }
    void quad(const V3& a, const V3& b, const V3& c, const V3& d, const std::string& m) {
        mesh.add_quad(a, b, c, d, material_index.at(m), uv_per_m.at(m));
    }
    void box(double x0, double y0, double z0, double x1, double y1, double z1, const std::string& m) {
        mesh.add_box(V3(x0, y0, z0), V3(x1, y1, z1), material_index.at(m), uv_per_m.at(m));
    }
    void floor(const Eigen::AlignedBox2d& r, const std::string& m) {
        const float x0 = r.min().x(), y0 = r.min().y(), x1 = r.max().x(), y1 = r.max().y();
        quad({x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}, m);
    }
    void floor_and_ceiling(const Eigen::AlignedBox2d& r, double h, const std::string& m) {
        floor(r, m);
        const float x0 = r.min().x(), y0 = r.min().y(), x1 = r.max().x(), y1 = r.max().y();
        const float z = static_cast<float>(h);
        quad({x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}, "ceiling");
    }
    // A table: top and four legs.
    void table(double x0, double y0, double x1, double y1, double height, const std::string& m) {
        box(x0, y0, height - 0.04, x1, y1, height, m);
        const double s = 0.05;
        for (double x : {x0 + 0.03, x1 - 0.03 - s}) {
            for (double y : {y0 + 0.03, y1 - 0.03 - s}) box(x, y, 0, x + s, y + s, height - 0.04, m);
        }
    }
};

// A wall along x from x0 to x1 at y in [y0, y0 + t], with door openings (x ranges) cut out and
// lintels above them.
void wall_x(Builder& b, double x0, double x1, double y0, double t, double h,
            const std::vector<std::pair<double, double>>& openings, double door_h,
            const std::string& m) {
    double x = x0;
    for (const auto& [d0, d1] : openings) {
        b.box(x, y0, 0, d0, y0 + t, h, m);
        b.box(d0, y0, door_h, d1, y0 + t, h, m);
        b.floor(Eigen::AlignedBox2d(Eigen::Vector2d(d0, y0), Eigen::Vector2d(d1, y0 + t)),
                "door_threshold");
        x = d1;
    }
    b.box(x, y0, 0, x1, y0 + t, h, m);
}

void wall_y(Builder& b, double y0, double y1, double x0, double t, double h, const std::string& m) {
    b.box(x0, y0, 0, x0 + t, y1, h, m);
}

}  // namespace

BuildingPlan builtin_building_plan() {
    using B = Eigen::AlignedBox2d;
    using P = Eigen::Vector2d;
    BuildingPlan plan;
    plan.spaces = {
        {"corridor", false, B(P(0.0, 0.0), P(14.0, 2.0))},
        {"room_a", true, B(P(0.0, 2.1), P(6.0, 7.1))},
        {"room_b", true, B(P(6.1, 2.1), P(12.1, 7.1))},
        {"room_c", true, B(P(4.0, -5.1), P(10.5, -0.1))},
    };
    plan.doors = {
        {"room_a-corridor", P(2.95, 2.05), 0.9, 2.0, true},
        {"room_b-corridor", P(9.45, 2.05), 0.9, 2.0, true},
        {"room_c-corridor", P(6.95, -0.05), 0.9, 2.0, true},
    };
    return plan;
}

WorldMesh make_builtin_building(const BuildingPlan& plan) {
    Builder b;
    b.material("wall_room_a", {0.92f, 0.86f, 0.62f});
    b.material("wall_room_b", {0.62f, 0.76f, 0.90f});
    b.material("wall_room_c", {0.66f, 0.86f, 0.66f});
    b.material("wall_corridor", {0.88f, 0.88f, 0.86f});
    b.material("ceiling", {0.95f, 0.95f, 0.93f});
    b.material("door_threshold", {0.45f, 0.45f, 0.45f});
    b.material("wood_floor", V3::Ones(), wood_planks_texture(11), 2.0f);
    b.material("carpet", V3::Ones(), carpet_texture(12), 1.5f);
    b.material("floor_tiles", V3::Ones(), floor_tiles_texture(), 1.0f);
    b.material("brick", V3::Ones(), brick_texture(13), 1.2f);
    b.material("poster", V3::Ones(), calibration_poster_texture(), 1.2f);
    b.material("bookshelf", V3::Ones(), bookshelf_texture(14), 2.0f);
    b.material("furniture_wood", {0.55f, 0.38f, 0.22f});
    b.material("cabinet_metal", {0.45f, 0.47f, 0.50f});
    b.material("sofa_fabric", {0.70f, 0.15f, 0.12f});
    b.material("cardboard", {0.72f, 0.58f, 0.38f});
    b.material("concrete", {0.60f, 0.60f, 0.58f});
    b.material("whiteboard_remission0.85", {0.97f, 0.97f, 0.97f});

    const double h = plan.ceiling_m, t = plan.wall_thickness_m, dh = 2.0;
    auto door_span = [&](int i) {
        const Door& d = plan.doors[i];
        return std::make_pair(d.centre.x() - d.width_m / 2, d.centre.x() + d.width_m / 2);
    };
    // Floors and ceilings.
    const std::map<std::string, std::string> floor_of = {
        {"corridor", "floor_tiles"}, {"room_a", "wood_floor"}, {"room_b", "wood_floor"},
        {"room_c", "carpet"}};
    for (const Space& s : plan.spaces) b.floor_and_ceiling(s.floor, h, floor_of.at(s.name));

    // Corridor walls (the north wall is rooms A and B's south wall, the south wall room C's north).
    wall_x(b, -t, 14.0 + t, 2.0, t, h, {door_span(0), door_span(1)}, dh, "wall_corridor");
    wall_x(b, -t, 14.0 + t, -t, t, h, {door_span(2)}, dh, "wall_corridor");
    wall_y(b, 0.0, 2.0, -t, t, h, "wall_corridor");
    wall_y(b, 0.0, 2.0, 14.0, t, h, "wall_corridor");
    // Room A and B.
    wall_y(b, 2.1, 7.1, -t, t, h, "wall_room_a");
    wall_x(b, -t, 6.1, 7.1, t, h, {}, dh, "wall_room_a");
    wall_y(b, 2.1, 7.1, 6.0, t, h, "wall_room_b");
    wall_x(b, 6.1, 12.1 + t, 7.1, t, h, {}, dh, "wall_room_b");
    wall_y(b, 2.1, 7.1, 12.1, t, h, "wall_room_b");
    // Room C.
    wall_y(b, -5.1, -0.1, 4.0 - t, t, h, "wall_room_c");
    wall_y(b, -5.1, -0.1, 10.5, t, h, "wall_room_c");
    wall_x(b, 4.0 - t, 10.5 + t, -5.1 - t, t, h, {}, dh, "wall_room_c");

    // Room A: a table, a cabinet, a box and a poster.
    b.table(2.0, 4.0, 3.2, 4.8, 0.76, "furniture_wood");
    b.box(0.1, 6.5, 0.0, 1.1, 7.05, 1.8, "cabinet_metal");
    b.box(4.8, 2.4, 0.0, 5.5, 3.0, 0.5, "cardboard");
    b.box(0.0, 3.5, 1.0, 0.01, 4.7, 1.9, "poster");
    // Room B: a sofa, a low table, a bookshelf and a brick panel.
    b.box(8.0, 6.2, 0.0, 10.0, 7.0, 0.45, "sofa_fabric");
    b.box(8.0, 6.85, 0.45, 10.0, 7.05, 0.9, "sofa_fabric");
    b.table(8.5, 4.5, 9.5, 5.2, 0.40, "furniture_wood");
    b.box(11.7, 3.5, 0.0, 12.05, 5.5, 2.0, "bookshelf");
    b.box(6.1, 3.0, 0.0, 6.11, 5.4, 2.6, "brick");
    // Room C: two desks, a pillar, a whiteboard and a poster.
    b.table(4.5, -4.9, 6.1, -4.1, 0.76, "furniture_wood");
    b.table(8.4, -4.9, 10.0, -4.1, 0.76, "furniture_wood");
    b.box(7.0, -2.8, 0.0, 7.3, -2.5, h, "concrete");
    b.box(6.0, -5.1, 0.9, 8.5, -5.09, 2.0, "whiteboard_remission0.85");
    b.box(10.49, -3.5, 1.0, 10.5, -2.3, 1.9, "poster");
    // Corridor: a bench and a poster.
    b.box(12.5, 1.6, 0.0, 13.8, 1.95, 0.45, "furniture_wood");
    b.box(1.0, 0.0, 1.0, 2.2, 0.01, 1.9, "poster");
    return b.mesh;
}

}  // namespace nbv::assets
