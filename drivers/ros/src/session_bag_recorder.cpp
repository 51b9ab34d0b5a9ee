// The session's bag as a mission writes it (session_bag.hpp's SessionBagRecorder): the robot's
// raw inputs as they came, what the mission made of them, and a marker per image.
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "nbv/drivers/ros/session_bag.hpp"

namespace nbv::drivers {

struct SessionBagRecorder::Ros {
    std::mutex mutex;
    rosbag::Bag bag;
    std::size_t messages = 0;
    std::set<std::string> heard;  ///< the topics written to (resolved names)
    std::string images_topic;
    std::vector<ros::Subscriber> subscribers;

    template <typename M>
    void write(const std::string& topic, const M& m) {
        const std::lock_guard<std::mutex> lock(mutex);
        bag.write(topic, ros::Time::now(), m);
        ++messages;
        heard.insert(topic);
    }
    template <typename M>
    void record(ros::NodeHandle& nh, const std::string& topic) {
        const std::string resolved = nh.resolveName(topic);
        subscribers.push_back(nh.subscribe<M>(topic, 400, [this, resolved](const typename M::ConstPtr& m) { write(resolved, *m); }));
    }
};

SessionBagRecorder::SessionBagRecorder(std::shared_ptr<RosNode> node, const std::filesystem::path& path, BagTopics topics)
    : node_(std::move(node)), ros_(std::make_unique<Ros>()) {
    try {
        ros_->bag.open(path.string(), rosbag::bagmode::Write);
    } catch (const rosbag::BagException& e) {
        throw BagError(path.string() + ": cannot write the bag (" + e.what() + ")");
    }
    ros::NodeHandle& nh = node_->handle();
    ros_->images_topic = nh.resolveName(topics.images);
    // The raw inputs, as the robot published them ...
    ros_->record<sensor_msgs::LaserScan>(nh, topics.scan);
    ros_->record<sensor_msgs::JointState>(nh, topics.joint);
    ros_->record<nav_msgs::Odometry>(nh, topics.odom);
    ros_->record<tf2_msgs::TFMessage>(nh, "/tf");
    ros_->record<tf2_msgs::TFMessage>(nh, "/tf_static");  // latched: the mounts, once
    ros_->record<sensor_msgs::Image>(nh, topics.camera);
    ros_->record<sensor_msgs::CameraInfo>(nh, topics.camera_info);
    if (!topics.cloud.empty()) ros_->record<sensor_msgs::PointCloud2>(nh, topics.cloud);
    // ... and what the mission made of them.
    ros_->record<nav_msgs::OccupancyGrid>(nh, "grid");
    ros_->record<std_msgs::String>(nh, "mission_events");
}

SessionBagRecorder::~SessionBagRecorder() {
    ros_->subscribers.clear();  // no callback writes after this
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    ros_->bag.close();
}

void SessionBagRecorder::image(const std::string& name, const RosImageWindow& window, double picture_s) {
    nlohmann::json marker{{"name", name}, {"first_line_s", window.first_line_s}, {"last_line_s", window.last_line_s}};
    if (picture_s > 0) marker["picture_s"] = picture_s;
    std_msgs::String m;
    m.data = marker.dump();
    ros_->write(ros_->images_topic, m);
}

std::vector<std::string> SessionBagRecorder::wait_for(const std::vector<std::string>& topics, double wait_s) const {
    ros::NodeHandle& nh = node_->handle();
    std::vector<std::string> resolved;
    for (const std::string& t : topics) resolved.push_back(nh.resolveName(t));
    std::vector<std::string> missing;
    for (const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);;
         std::this_thread::sleep_for(std::chrono::milliseconds(10))) {
        missing.clear();
        {
            const std::lock_guard<std::mutex> lock(ros_->mutex);
            for (std::size_t k = 0; k < topics.size(); ++k) {
                if (!ros_->heard.count(resolved[k])) missing.push_back(topics[k]);
            }
        }
        if (missing.empty() || std::chrono::steady_clock::now() >= until) return missing;
    }
}

std::size_t SessionBagRecorder::messages() const {
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    return ros_->messages;
}

}  // namespace nbv::drivers
