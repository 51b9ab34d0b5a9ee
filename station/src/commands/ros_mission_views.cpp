#include "commands/ros_mission_views.hpp"

#include <functional>
#include <string>
#include <utility>

namespace nbv::station {
namespace {

/// The grid's cells as an occupancy grid, each cell's value `value(col, row)`.
template <typename Value>
drivers::OccupancyLayer layer_of(const AttributedGrid& grid, Value&& value) {
    drivers::OccupancyLayer layer;
    layer.cols = grid.cols(), layer.rows = grid.rows(), layer.cell_m = grid.config().cell_m, layer.origin = grid.origin();
    layer.cells.resize(static_cast<std::size_t>(layer.cols) * layer.rows);
    for (int r = 0; r < layer.rows; ++r) {
        for (int c = 0; c < layer.cols; ++c) layer.cells[static_cast<std::size_t>(r) * layer.cols + c] = value(c, r);
    }
    return layer;
}

/// Each of the grid's attributes (paper, section III) as a layer of its own: 100 where it holds, 0
/// where the cell is explored and it does not, -1 unexplored (explored itself: 100 or 0).
void publish_attributes(drivers::MissionPublisher& publisher, const AttributedGrid& grid) {
    const std::pair<const char*, std::function<bool(int, int)>> attributes[] = {
        {"explored", [&](int c, int r) { return grid.at(c, r).is_explored(); }},
        {"ground", [&](int c, int r) { return grid.at(c, r).is_ground; }},
        {"wall", [&](int c, int r) { return grid.at(c, r).is_wall; }},
        {"low_obstacle", [&](int c, int r) { return grid.has_low_obstacle(c, r); }},
        {"high_obstacle", [&](int c, int r) { return grid.has_high_obstacle(c, r); }},
        {"near_obstacle", [&](int c, int r) { return grid.at(c, r).is_near_obstacle; }},
    };
    for (const auto& [name, holds] : attributes) {
        const bool explored_layer = std::string(name) == "explored";
        publisher.grid_layer(name, layer_of(grid, [&](int c, int r) -> std::int8_t {
            if (holds(c, r)) return 100;
            return explored_layer || grid.at(c, r).is_explored() ? 0 : -1;
        }));
    }
}

}  // namespace

drivers::OccupancyLayer occupancy_of(const AttributedGrid& grid) {
    return layer_of(grid, [&](int c, int r) -> std::int8_t {
        const GridCell& cell = grid.at(c, r);
        return !cell.is_explored() ? -1 : grid.has_low_obstacle(c, r) || grid.has_high_obstacle(c, r) ? 100 : cell.is_ground ? 0 : 50;
    });
}

drivers::HeightLayer heights_of(const AttributedGrid& grid) {
    drivers::HeightLayer layer;
    layer.floor_z_m = grid.config().floor_z_m;
    for (int r = 0; r < grid.rows(); ++r) {
        for (int c = 0; c < grid.cols(); ++c) {
            const GridCell& cell = grid.at(c, r);
            if (cell.is_explored()) layer.cells.push_back({grid.cell_center(c, r), cell.min_height_m, cell.max_height_m});
        }
    }
    return layer;
}

void publish_grid(drivers::MissionPublisher& publisher, const AttributedGrid& grid) {
    publisher.grid(occupancy_of(grid));
    publish_attributes(publisher, grid);
    publisher.heights(heights_of(grid));
}

drivers::MissionMarkers mission_markers(const Mission& mission) {
    drivers::MissionMarkers markers;
    const std::vector<LogEntry>& log = mission.log();
    for (auto e = log.rbegin(); e != log.rend(); ++e) {
        if (e->event != MissionEvent::Proposal) continue;
        markers.has_proposal = true, markers.goal = e->goal, markers.path = e->waypoints;
        break;
    }
    for (const Door& d : mission.planner().doors().doors()) markers.doors.push_back({d.center, d.crossing_yaw_rad, d.width_m, d.used});
    for (std::size_t i = 0; i < mission.map().size(); ++i) {
        markers.robot_path.push_back(mission.map().scan(static_cast<int>(i)).T_map_scan.translation().head<2>());
    }
    return markers;
}

}  // namespace nbv::station
