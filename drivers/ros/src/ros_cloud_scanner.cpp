#include "nbv/drivers/ros/ros_cloud_scanner.hpp"

#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "cloud_conversions.hpp"

namespace nbv::drivers {

void RosCloudScannerConfig::validate() const {
    const auto bad = [](const std::string& what) { throw std::invalid_argument("ROS cloud scanner: " + what); };
    if (cloud_topic.empty() || base_frame.empty()) bad("cloud_topic and base_frame must be named");
    if (!(geometry.alpha_step_rad > 0) || !(geometry.beta_step_rad > 0) || !(geometry.cone_rad > 0)) {
        bad("the geometry's steps and cone must be > 0");
    }
    if (!(image_timeout_s > 0) || !(tf_wait_s > 0)) bad("image_timeout_s and tf_wait_s must be > 0");
}

struct RosCloudScanner::Ros {
    ros::Subscriber cloud;
    tf2_ros::Buffer tf{ros::Duration(30.0)};
    std::unique_ptr<tf2_ros::TransformListener> listener;
    std::mutex mutex;
    double since_s = -1.0;          ///< asked for at; < 0: not collecting
    double previous_stamp_s = -1.0; ///< the sweep before the latest
    sensor_msgs::PointCloud2::ConstPtr taken;
    int clouds = 0;
};

RosCloudScanner::RosCloudScanner(std::shared_ptr<RosNode> node, RosCloudScannerConfig config, const Eigen::Isometry3d& T_robot_scanner)
    : node_(std::move(node)), config_(std::move(config)), T_scanner_robot_(T_robot_scanner.inverse()), ros_(std::make_unique<Ros>()) {
    config_.validate();
    ros::NodeHandle& nh = node_->handle();
    ros_->listener = std::make_unique<tf2_ros::TransformListener>(ros_->tf, nh);
    ros_->cloud = nh.subscribe<sensor_msgs::PointCloud2>(config_.cloud_topic, 2, [this](const sensor_msgs::PointCloud2::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ++ros_->clouds;
        // A sweep that began after the request: the one before it ended after it.
        if (ros_->since_s >= 0 && !ros_->taken && ros_->previous_stamp_s >= ros_->since_s) ros_->taken = m;
        ros_->previous_stamp_s = m->header.stamp.toSec();
    });
}

RosCloudScanner::~RosCloudScanner() = default;

Acquisition RosCloudScanner::acquire() {
    Acquisition out;
    const auto fail = [&](DeviceStatus s, const std::string& why) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->since_s = -1.0, ros_->taken.reset();
        out.status = s, out.detail = why;
        return out;
    };
    if (interrupted_.load()) return fail(DeviceStatus::Interrupted, "interrupted before the image began");
    const double began = ros::Time::now().toSec();
    {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->since_s = began, ros_->taken.reset(), ros_->clouds = 0;
    }
    sensor_msgs::PointCloud2::ConstPtr m;
    while (!m) {
        if (interrupted_.load()) return fail(DeviceStatus::Interrupted, "interrupted during the image: discarded");
        if (ros::Time::now().toSec() - began > config_.image_timeout_s) {
            const std::lock_guard<std::mutex> lock(ros_->mutex);
            const int clouds = ros_->clouds;
            ros_->since_s = -1.0;
            out.status = DeviceStatus::Timeout;
            out.detail = "no whole sweep within " + std::to_string(config_.image_timeout_s) + " s (" + std::to_string(clouds) +
                         " clouds on " + config_.cloud_topic + ")";
            return out;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        m = ros_->taken;
    }
    {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->since_s = -1.0, ros_->taken.reset();
    }
    // The sweep's frame may reach tf a little after the sweep: wait for it (sweep_image says if not).
    if (m->header.frame_id != config_.base_frame) {
        (void)ros_->tf.canTransform(config_.base_frame, m->header.frame_id, m->header.stamp, ros::Duration(config_.tf_wait_s));
    }
    std::string why;
    switch (sweep_image(*m, ros_->tf, config_.base_frame, T_scanner_robot_, config_.geometry, out.image, &report_, why)) {
        case SweepProblem::NoTf: return fail(DeviceStatus::Timeout, why);
        // A sweep without points is not a scanner this driver can read: the mission must stop.
        case SweepProblem::NoPoints: return fail(DeviceStatus::DeviceLost, config_.cloud_topic + ": " + why);
        case SweepProblem::None: break;
    }
    last_stamp_s_ = out.image.stamp_s;
    return out;
}

}  // namespace nbv::drivers
