#include "nbv/drivers/ros/mission_publisher.hpp"

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "ros_conversions.hpp"

namespace nbv::drivers {
namespace {

geometry_msgs::Point point(const Eigen::Vector2d& xy, double z = 0.05) {
    geometry_msgs::Point p;
    p.x = xy.x(), p.y = xy.y(), p.z = z;
    return p;
}

visualization_msgs::Marker marker(const std::string& ns, int id, int type, double r, double g, double b) {
    visualization_msgs::Marker m;
    m.header.frame_id = "map", m.header.stamp = ros::Time::now();
    m.ns = ns, m.id = id, m.type = type, m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = 0.05;
    m.color.r = static_cast<float>(r), m.color.g = static_cast<float>(g), m.color.b = static_cast<float>(b), m.color.a = 1.0f;
    return m;
}

}  // namespace

struct MissionPublisher::Ros {
    ros::Publisher model, grid, heights, markers, events;
    std::map<std::string, ros::Publisher> layers;  ///< grid/NAME
    tf2_ros::TransformBroadcaster tf;
    ros::WallTimer timer;
    std::mutex mutex;
    bool has_tf = false;
    geometry_msgs::TransformStamped map_odom;
};

MissionPublisher::MissionPublisher(std::shared_ptr<RosNode> node) : node_(std::move(node)), ros_(std::make_unique<Ros>()) {
    ros::NodeHandle& nh = node_->handle();
    ros_->model = nh.advertise<sensor_msgs::PointCloud2>("model", 1, /*latch=*/true);
    ros_->grid = nh.advertise<nav_msgs::OccupancyGrid>("grid", 1, /*latch=*/true);
    ros_->heights = nh.advertise<sensor_msgs::PointCloud2>("grid/heights", 1, /*latch=*/true);
    ros_->markers = nh.advertise<visualization_msgs::MarkerArray>("mission_markers", 1, /*latch=*/true);
    ros_->events = nh.advertise<std_msgs::String>("mission_events", 100);
    ros_->timer = nh.createWallTimer(ros::WallDuration(0.1), [this](const ros::WallTimerEvent&) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        if (!ros_->has_tf) return;
        ros_->map_odom.header.stamp = ros::Time::now();
        ros_->tf.sendTransform(ros_->map_odom);
    });
}

MissionPublisher::~MissionPublisher() { ros_->timer.stop(); }

void MissionPublisher::model(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& colors) {
    sensor_msgs::PointCloud2 cloud;
    cloud.header.frame_id = "map", cloud.header.stamp = ros::Time::now();
    sensor_msgs::PointCloud2Modifier modifier(cloud);
    modifier.setPointCloud2FieldsByString(2, "xyz", "rgb");
    modifier.resize(points.size());
    sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
    sensor_msgs::PointCloud2Iterator<std::uint8_t> r(cloud, "r"), g(cloud, "g"), b(cloud, "b");
    const auto byte = [](float v) { return static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(v, 0.0f, 1.0f))); };
    for (std::size_t i = 0; i < points.size(); ++i, ++x, ++y, ++z, ++r, ++g, ++b) {
        *x = points[i].x(), *y = points[i].y(), *z = points[i].z();
        const Eigen::Vector3f c = i < colors.size() ? colors[i] : Eigen::Vector3f(0.7f, 0.7f, 0.7f);
        *r = byte(c.x()), *g = byte(c.y()), *b = byte(c.z());
    }
    ros_->model.publish(cloud);
}

namespace {

nav_msgs::OccupancyGrid occupancy_grid(const OccupancyLayer& layer) {
    nav_msgs::OccupancyGrid g;
    g.header.frame_id = "map", g.header.stamp = ros::Time::now();
    g.info.map_load_time = g.header.stamp;
    g.info.resolution = static_cast<float>(layer.cell_m);
    g.info.width = static_cast<std::uint32_t>(layer.cols), g.info.height = static_cast<std::uint32_t>(layer.rows);
    g.info.origin.position.x = layer.origin.x(), g.info.origin.position.y = layer.origin.y();
    g.info.origin.orientation.w = 1.0;
    g.data = layer.cells;
    return g;
}

}  // namespace

void MissionPublisher::grid(const OccupancyLayer& layer) { ros_->grid.publish(occupancy_grid(layer)); }

void MissionPublisher::heights(const HeightLayer& layer) {
    sensor_msgs::PointCloud2 cloud;
    cloud.header.frame_id = "map", cloud.header.stamp = ros::Time::now();
    sensor_msgs::PointCloud2Modifier modifier(cloud);
    modifier.setPointCloud2Fields(5, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z", 1,
                                  sensor_msgs::PointField::FLOAT32, "min_height_m", 1, sensor_msgs::PointField::FLOAT32,
                                  "max_height_m", 1, sensor_msgs::PointField::FLOAT32);
    modifier.resize(layer.cells.size());
    sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z"), lo(cloud, "min_height_m"),
        hi(cloud, "max_height_m");
    for (const HeightCell& c : layer.cells) {
        *x = static_cast<float>(c.center.x()), *y = static_cast<float>(c.center.y());
        *z = static_cast<float>(layer.floor_z_m) + c.max_height_m;
        *lo = c.min_height_m, *hi = c.max_height_m;
        ++x, ++y, ++z, ++lo, ++hi;
    }
    ros_->heights.publish(cloud);
}

void MissionPublisher::grid_layer(const std::string& name, const OccupancyLayer& layer) {
    auto it = ros_->layers.find(name);
    if (it == ros_->layers.end()) {
        it = ros_->layers.emplace(name, node_->handle().advertise<nav_msgs::OccupancyGrid>("grid/" + name, 1, /*latch=*/true)).first;
    }
    it->second.publish(occupancy_grid(layer));
}

void MissionPublisher::markers(const MissionMarkers& in) {
    visualization_msgs::MarkerArray out;
    visualization_msgs::Marker clear;
    clear.header.frame_id = "map", clear.action = visualization_msgs::Marker::DELETEALL;
    out.markers.push_back(clear);
    if (in.has_proposal) {
        visualization_msgs::Marker goal = marker("proposal", 0, visualization_msgs::Marker::ARROW, 1.0, 0.5, 0.0);
        goal.pose.position = point(in.goal.translation(), 0.1);
        goal.pose.orientation = yaw_quaternion(in.goal.yaw_rad);
        goal.scale.x = 0.6, goal.scale.y = goal.scale.z = 0.1;
        out.markers.push_back(goal);
        visualization_msgs::Marker path = marker("proposal", 1, visualization_msgs::Marker::LINE_STRIP, 1.0, 0.5, 0.0);
        for (const Eigen::Vector2d& w : in.path) path.points.push_back(point(w));
        if (path.points.size() >= 2) out.markers.push_back(path);
    }
    for (std::size_t i = 0; i < in.doors.size(); ++i) {
        const DoorMarker& d = in.doors[i];
        visualization_msgs::Marker m = marker("doors", static_cast<int>(i), visualization_msgs::Marker::LINE_LIST,
                                              d.used ? 0.1 : 1.0, d.used ? 0.8 : 0.8, 0.1);
        const Eigen::Vector2d across(-std::sin(d.crossing_yaw_rad), std::cos(d.crossing_yaw_rad));
        m.points = {point(d.center - 0.5 * d.width_m * across, 0.1), point(d.center + 0.5 * d.width_m * across, 0.1)};
        m.scale.x = 0.08;
        out.markers.push_back(m);
    }
    visualization_msgs::Marker path = marker("robot_path", 0, visualization_msgs::Marker::LINE_STRIP, 0.2, 0.4, 1.0);
    for (const Eigen::Vector2d& p : in.robot_path) path.points.push_back(point(p));
    if (path.points.size() >= 2) out.markers.push_back(path);
    ros_->markers.publish(out);
}

void MissionPublisher::event(const std::string& json) {
    std_msgs::String m;
    m.data = json;
    ros_->events.publish(m);
}

void MissionPublisher::map_to_odom(const Pose2& estimate, const Pose2& odometry) {
    const Pose2 T = estimate * odometry.inverse();
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    ros_->map_odom = transform_message(T.to_isometry(), "map", "odom", ros::Time::now());
    ros_->has_tf = true;
    ros_->tf.sendTransform(ros_->map_odom);
}

}  // namespace nbv::drivers
