#pragma once
// What a mission shows on ROS, for RViz (assets/rviz/nbv_station.rviz) or Foxglove: the model
// (sensor_msgs/PointCloud2 on `model`, x y z rgb, latched), the attributed grid as an occupancy
// grid (nav_msgs/OccupancyGrid on `grid`, latched: 100 an obstacle, 0 ground, -1 unexplored,
// 50 explored otherwise) and one grid per attribute (`grid/NAME`, latched: 100 where the attribute
// holds, 0 where the cell is explored and it does not, -1 unexplored), the cells' min/max heights
// (sensor_msgs/PointCloud2 on `grid/heights`, latched), the proposal, the doors and the robot's
// path (visualization_msgs/MarkerArray on `mission_markers`), the mission's events (std_msgs/String on
// `mission_events`, one JSON object each, as summary.json's log entries) and tf map -> odom
// (from the mission's estimate and the robot's odometry, sent 10 times a second). All in frame
// `map`. Plain data in: the station turns its mission into these.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "nbv/drivers/ros/ros_node.hpp"
#include "nbv/engine/math/pose2.hpp"

namespace nbv::drivers {

struct OccupancyLayer {
    int cols = 0, rows = 0;
    double cell_m = 0.05;
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< cell (0, 0)'s lower corner
    std::vector<std::int8_t> cells;                    ///< row-major from the origin
};

/// The explored cells' heights (an occupancy grid holds none): one point per cell, at its centre.
struct HeightCell {
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    float min_height_m = 0.0f;  ///< above the floor, of the cell's lowest point
    float max_height_m = 0.0f;  ///< above the floor, of its highest
};

struct HeightLayer {
    double floor_z_m = 0.0;  ///< the floor's height in the map frame
    std::vector<HeightCell> cells;
};

struct DoorMarker {
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    double crossing_yaw_rad = 0.0;
    double width_m = 0.0;
    bool used = false;
};

struct MissionMarkers {
    bool has_proposal = false;
    Pose2 goal;
    std::vector<Eigen::Vector2d> path;        ///< the proposal's, robot to goal
    std::vector<DoorMarker> doors;
    std::vector<Eigen::Vector2d> robot_path;  ///< the images' places, in order
};

class MissionPublisher {
public:
    explicit MissionPublisher(std::shared_ptr<RosNode> node);
    ~MissionPublisher();
    MissionPublisher(const MissionPublisher&) = delete;
    MissionPublisher& operator=(const MissionPublisher&) = delete;

    void model(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& colors);
    void grid(const OccupancyLayer& layer);
    /// One attribute's layer on `grid/NAME` (its publisher advertised on first use).
    void grid_layer(const std::string& name, const OccupancyLayer& layer);
    /// The heights on `grid/heights` (sensor_msgs/PointCloud2, latched): per explored cell x, y,
    /// z (its highest point in the map frame, so that RViz draws the height map) and the float32
    /// fields min_height_m and max_height_m (above the floor, the grid's own values).
    void heights(const HeightLayer& layer);
    void markers(const MissionMarkers& markers);
    void event(const std::string& json);
    /// The mission's estimate where the robot's odometry (its odom frame) read `odometry`.
    void map_to_odom(const Pose2& estimate, const Pose2& odometry);

private:
    struct Ros;
    std::shared_ptr<RosNode> node_;
    std::unique_ptr<Ros> ros_;
};

}  // namespace nbv::drivers
