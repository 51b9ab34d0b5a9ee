#include "render/session_ratings.hpp"

#include <algorithm>
#include <cmath>

#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "nbv/engine/planning/grid_path.hpp"

namespace nbv::station {

SessionRatings rate_session(const SessionContents& session, const SessionSceneOptions& options) {
    SessionRatings r;
    GridConfig config;
    config.floor_z_m = options.floor_z_m;
    config = grid_config_for(session.robot, config);  // the grid the mission built, for its robot
    r.grid = AttributedGrid(config);
    const std::vector<Eigen::Vector3d> poses = robot_poses(session);
    for (std::size_t i = 0; i < session.images.size(); ++i) {
        const drivers::SessionImage& image = session.images[i];
        // As in the mission: an image that failed to register is only a guess, not in the grid.
        if (!image.pose.registered && i > 0) continue;
        r.grid.add_image(image.scan.points, image.pose.T_map_scan);
        r.grid.mark_driven(poses[i].head<2>(), config.robot_radius_m);
    }
    r.grid.update_indirect();
    const NbvParams params;
    r.ratings = rate_views(r.grid, params.room_rating);
    if (poses.empty()) {
        r.why_none = "the session has no images";
        return r;
    }
    const NbvPlanner planner(params);
    const PathPlanner paths(r.grid, params.path);
    const Pose2 robot{poses.back().x(), poses.back().y(), poses.back().z()};
    // As the mission rates a space's views: nothing behind a door counts (every door found
    // here; the review does not know which the mission crossed).
    const std::vector<std::uint8_t> openings = door_openings(r.grid, find_doors(r.grid, params.doors));
    r.next_view = planner.best_view(r.grid, paths, robot, params.room_rating, r.why_none, openings);
    return r;
}

Eigen::Vector3f heat_color(double t) {
    t = std::clamp(t, 0.0, 1.0);
    const Eigen::Vector3f stops[] = {{0.10f, 0.15f, 0.55f}, {0.10f, 0.65f, 0.45f}, {0.95f, 0.85f, 0.15f}, {0.90f, 0.15f, 0.10f}};
    const double x = t * 3.0;
    const int k = std::min(2, static_cast<int>(x));
    const float f = static_cast<float>(x - k);
    return (1.0f - f) * stops[k] + f * stops[k + 1];
}

void add_rating_overlay(Scene& scene, const SessionRatings& r, double floor_z_m, double arrow_every_m) {
    const ViewRatings& v = r.ratings;
    float best = 0.0f;
    for (float g : v.rating) best = std::max(best, g);
    if (best <= 0.0f) return;
    const float s = static_cast<float>(r.grid.config().cell_m), z = static_cast<float>(floor_z_m) + 0.03f;
    ColoredMesh heat;
    LineSet arrows;
    const int every = std::max(1, static_cast<int>(std::lround(arrow_every_m / s)));
    for (int row = 0; row < v.rows; ++row) {
        for (int col = 0; col < v.cols; ++col) {
            const float g = v.at(col, row);
            if (g < 0) continue;
            const Eigen::Vector2d c = r.grid.cell_center(col, row);
            const Eigen::Vector3f color = heat_color(g / best);
            const std::uint32_t base = static_cast<std::uint32_t>(heat.positions.size());
            for (const auto& [dx, dy] : {std::pair{-0.5f, -0.5f}, {0.5f, -0.5f}, {0.5f, 0.5f}, {-0.5f, 0.5f}}) {
                heat.positions.emplace_back(static_cast<float>(c.x()) + dx * s, static_cast<float>(c.y()) + dy * s, z);
                heat.colors.push_back(color);
            }
            heat.indices.insert(heat.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
            if (col % every == 0 && row % every == 0) {
                const float yaw = v.yaw_rad[v.index(col, row)];
                const Eigen::Vector3f p(static_cast<float>(c.x()), static_cast<float>(c.y()), z + 0.01f);
                const Eigen::Vector3f f(std::cos(yaw), std::sin(yaw), 0.0f), l(-f.y(), f.x(), 0.0f);
                const float length = 0.1f + 0.25f * g / best;
                const Eigen::Vector3f tip = p + length * f, white(0.95f, 0.95f, 0.95f);
                arrows.add(p, tip, white);
                arrows.add(tip, tip - 0.07f * f + 0.05f * l, white);
                arrows.add(tip, tip - 0.07f * f - 0.05f * l, white);
            }
        }
    }
    if (r.next_view) {
        const Proposal& p = *r.next_view;
        const Eigen::Vector3f cyan(0.1f, 0.95f, 0.95f);
        for (std::size_t k = 1; k < p.waypoints.size(); ++k) {
            arrows.add({static_cast<float>(p.waypoints[k - 1].x()), static_cast<float>(p.waypoints[k - 1].y()), z + 0.02f},
                       {static_cast<float>(p.waypoints[k].x()), static_cast<float>(p.waypoints[k].y()), z + 0.02f}, cyan);
        }
        const Eigen::Vector3f g(static_cast<float>(p.goal.x_m), static_cast<float>(p.goal.y_m), z + 0.02f);
        const Eigen::Vector3f f(std::cos(static_cast<float>(p.goal.yaw_rad)), std::sin(static_cast<float>(p.goal.yaw_rad)), 0.0f);
        const Eigen::Vector3f l(-f.y(), f.x(), 0.0f), tip = g + 0.8f * f;
        arrows.add(g, tip, cyan);
        arrows.add(tip, tip - 0.25f * f + 0.15f * l, cyan);
        arrows.add(tip, tip - 0.25f * f - 0.15f * l, cyan);
        arrows.add(g + 0.2f * l, g - 0.2f * l, cyan);
    }
    scene.meshes.push_back(std::move(heat));
    scene.lines.push_back(std::move(arrows));
}

}  // namespace nbv::station
