#pragma once
// What a ROS mission shows of its state: the attributed grid as occupancy grids and heights, and
// the markers (the proposal, the doors, the robot's path). Conversions only; the publisher sends.
#include "nbv/drivers/ros/mission_publisher.hpp"
#include "nbv/engine/exploration/mission.hpp"

namespace nbv::station {

/// The grid as one occupancy grid (an obstacle 100, ground 0, unexplored -1, else 50).
drivers::OccupancyLayer occupancy_of(const AttributedGrid& grid);
/// The explored cells' min/max heights (the grid's, above the floor).
drivers::HeightLayer heights_of(const AttributedGrid& grid);
/// Publishes the grid: its occupancy, each attribute (paper, section III) as a layer of its own,
/// and its heights.
void publish_grid(drivers::MissionPublisher& publisher, const AttributedGrid& grid);
/// The mission's last proposal (goal and path), its doors and the robot's path through its images.
drivers::MissionMarkers mission_markers(const Mission& mission);

}  // namespace nbv::station
