#include "nbv/drivers/ros/sim_robot_node.hpp"

#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace nbv::drivers {
namespace {

geometry_msgs::Quaternion yaw_quaternion(double yaw) {
    geometry_msgs::Quaternion q;
    q.z = std::sin(0.5 * yaw), q.w = std::cos(0.5 * yaw);
    return q;
}

nav_msgs::Odometry odometry_message(const Pose2& p, const std::string& frame, const std::string& child, const ros::Time& t,
                                    double v, double w) {
    nav_msgs::Odometry m;
    m.header.stamp = t, m.header.frame_id = frame, m.child_frame_id = child;
    m.pose.pose.position.x = p.x_m, m.pose.pose.position.y = p.y_m;
    m.pose.pose.orientation = yaw_quaternion(p.yaw_rad);
    m.twist.twist.linear.x = v, m.twist.twist.angular.z = w;
    return m;
}

}  // namespace

struct SimRobotNode::Ros {
    ros::Subscriber cmd_vel;
    ros::Publisher odom, truth;
    tf2_ros::TransformBroadcaster tf;
    std::mutex mutex;
    double v = 0.0, w = 0.0, command_s = -1e9;  ///< the last command and when it came
    double applied_v = 0.0, applied_w = 0.0;
};

SimRobotNode::SimRobotNode(std::shared_ptr<RosNode> node, SimulatedRobot& sim, SimRobotNodeConfig config)
    : node_(std::move(node)), sim_(sim), config_(std::move(config)), ros_(std::make_unique<Ros>()) {
    if (!(config_.rate_hz >= 1 && config_.rate_hz <= 1000) || !(config_.command_timeout_s > 0) ||
        !(config_.max_speed_mps > 0) || !(config_.max_turn_rate_rad_s > 0)) {
        throw std::invalid_argument("simulated ROS robot: rate_hz must be in [1, 1000], command_timeout_s and the speeds > 0");
    }
    ros::NodeHandle& nh = node_->handle();
    ros_->cmd_vel = nh.subscribe<geometry_msgs::Twist>(config_.cmd_vel_topic, 5, [this](const geometry_msgs::Twist::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->v = std::isfinite(m->linear.x) ? m->linear.x : 0.0;
        ros_->w = std::isfinite(m->angular.z) ? m->angular.z : 0.0;
        ros_->command_s = ros::Time::now().toSec();
    });
    ros_->odom = nh.advertise<nav_msgs::Odometry>(config_.odom_topic, 20);
    ros_->truth = nh.advertise<nav_msgs::Odometry>(config_.truth_topic, 20);
}

SimRobotNode::~SimRobotNode() = default;

void SimRobotNode::tick(double dt) {
    double v = 0.0, w = 0.0;
    {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        if (ros::Time::now().toSec() - ros_->command_s <= config_.command_timeout_s) v = ros_->v, w = ros_->w;
    }
    // The robot's own limits: faster commands are driven at its top speed.
    v = std::clamp(v, -config_.max_speed_mps, config_.max_speed_mps);
    w = std::clamp(w, -config_.max_turn_rate_rad_s, config_.max_turn_rate_rad_s);
    ros_->applied_v = ros_->applied_w = 0.0;
    if (w != 0.0 && sim_.base().rotate(w * dt).completed) ros_->applied_w = w;
    if (v != 0.0) {
        const MotionResult r = sim_.base().translate(v * dt);
        if (r.completed) {
            ros_->applied_v = v;
        } else {
            contacts_.fetch_add(1);
        }
    }
}

void SimRobotNode::publish() {
    const ros::Time t = ros::Time::now();
    const Pose2 odom = sim_.base().odometry();
    ros_->odom.publish(odometry_message(odom, config_.odom_frame, config_.base_frame, t, ros_->applied_v, ros_->applied_w));
    ros_->truth.publish(odometry_message(sim_.true_pose(), config_.world_frame, config_.base_frame, t, ros_->applied_v, ros_->applied_w));
    geometry_msgs::TransformStamped tf;
    tf.header.stamp = t, tf.header.frame_id = config_.odom_frame, tf.child_frame_id = config_.base_frame;
    tf.transform.translation.x = odom.x_m, tf.transform.translation.y = odom.y_m;
    tf.transform.rotation = yaw_quaternion(odom.yaw_rad);
    ros_->tf.sendTransform(tf);
}

void SimRobotNode::run(const std::atomic<bool>& stop) {
    ros::WallRate rate(config_.rate_hz);
    const double dt = 1.0 / config_.rate_hz;
    while (!stop.load() && node_->ok()) {
        tick(dt);
        publish();
        rate.sleep();
    }
}

}  // namespace nbv::drivers
