#include "nbv/drivers/ros/ros_base.hpp"

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include <cmath>
#include <stdexcept>
#include <thread>

#include "nbv/engine/math/angles.hpp"
#include "ros_conversions.hpp"

namespace nbv::drivers {
namespace {

double now_s() { return ros::Time::now().toSec(); }

}  // namespace

void RosBaseConfig::validate() const {
    const auto bad = [](const std::string& what) { throw std::invalid_argument("ROS base: " + what); };
    if (cmd_vel_topic.empty() || odom_topic.empty()) bad("cmd_vel_topic and odom_topic must be named");
    if (!(max_speed_mps > 0) || !(max_turn_rate_rad_s > 0)) bad("max_speed_mps and max_turn_rate_rad_s must be > 0");
    if (!(min_speed_mps > 0 && min_speed_mps <= max_speed_mps)) bad("min_speed_mps must be in (0, max_speed_mps]");
    if (!(min_turn_rate_rad_s > 0 && min_turn_rate_rad_s <= max_turn_rate_rad_s)) {
        bad("min_turn_rate_rad_s must be in (0, max_turn_rate_rad_s]");
    }
    if (!(slow_down_s > 0) || !(tolerance_m > 0) || !(tolerance_rad > 0)) bad("slow_down_s and the tolerances must be > 0");
    if (!(control_hz >= 1 && control_hz <= 1000)) bad("control_hz must be in [1, 1000]");
    if (!(stall_s > 0) || !(answer_margin_s > 0) || !(odometry_timeout_s > 0)) {
        bad("stall_s, answer_margin_s and odometry_timeout_s must be > 0");
    }
}

struct RosBase::Ros {
    ros::Publisher cmd_vel;
    ros::Subscriber odom, e_stop;
};

RosBase::RosBase(std::shared_ptr<RosNode> node, RosBaseConfig config)
    : config_(std::move(config)), node_(std::move(node)), ros_(std::make_unique<Ros>()) {
    config_.validate();
    ros::NodeHandle& nh = node_->handle();
    epoch_s_ = now_s();
    ros_->cmd_vel = nh.advertise<geometry_msgs::Twist>(config_.cmd_vel_topic, 1);
    ros_->odom = nh.subscribe<nav_msgs::Odometry>(config_.odom_topic, 20, [this](const nav_msgs::Odometry::ConstPtr& m) {
        const Pose2 p{m->pose.pose.position.x, m->pose.pose.position.y, yaw_of(m->pose.pose.orientation)};
        const std::lock_guard<std::mutex> lock(mutex_);
        if (!first_) first_ = p;
        last_ = p;
        last_odometry_s_ = now_s();
    });
    if (!config_.e_stop_topic.empty()) {
        ros_->e_stop = nh.subscribe<std_msgs::Bool>(config_.e_stop_topic, 5,
                                                    [this](const std_msgs::Bool::ConstPtr& m) { e_stop_.store(m->data); });
    }
}

RosBase::~RosBase() {
    command(0.0, 0.0);
    ros_.reset();
}

void RosBase::command(double v_mps, double w_rad_s) {
    geometry_msgs::Twist t;
    t.linear.x = v_mps;
    t.angular.z = w_rad_s;
    ros_->cmd_vel.publish(t);
}

Pose2 RosBase::odometry() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!first_) return config_.start;
    return config_.start * (first_->inverse() * *last_);
}

std::optional<Pose2> RosBase::reported() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return last_;
}

double RosBase::time_s() const { return now_s() - epoch_s_; }

MotionResult RosBase::rotate(double angle_rad) { return move(true, angle_rad); }
MotionResult RosBase::translate(double distance_m) { return move(false, distance_m); }

MotionResult RosBase::move(bool turn, double amount) {
    MotionResult out;
    const double began = now_s();
    const auto end = [&](DeviceStatus status, const std::string& why) {
        command(0.0, 0.0);
        out.status = status, out.reason = why, out.duration_s = now_s() - began;
        return out;
    };
    if (interrupted_.load()) return end(DeviceStatus::Interrupted, "interrupted before the motion");
    if (e_stop_.load()) return end(DeviceStatus::Ok, "the e-stop is on (" + config_.e_stop_topic + ")");
    // The odometry first: a base that reports none cannot be followed.
    std::optional<Pose2> from;
    for (const double until = began + config_.odometry_timeout_s; !(from = reported());) {
        if (now_s() > until) return end(DeviceStatus::Timeout, "the base reports no odometry on " + config_.odom_topic);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const auto lost = [&](double t) {
        const std::lock_guard<std::mutex> lock(mutex_);
        return t - last_odometry_s_ > config_.odometry_timeout_s ? std::optional<double>(t - last_odometry_s_) : std::nullopt;
    };
    const auto lost_words = [&](double silent_s) {
        return "no odometry on " + config_.odom_topic + " for " + std::to_string(silent_s) + " s: the base is gone";
    };
    if (const std::optional<double> silent = lost(now_s())) return end(DeviceStatus::DeviceLost, lost_words(*silent));
    // ... and someone to obey the commands: one sent before ROS joins them is lost, and the base
    // would look blocked.
    for (const double until = now_s() + config_.odometry_timeout_s; ros_->cmd_vel.getNumSubscribers() == 0;) {
        if (now_s() > until) return end(DeviceStatus::Timeout, "nobody takes the commands on " + config_.cmd_vel_topic);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const double speed = turn ? config_.max_turn_rate_rad_s : config_.max_speed_mps;
    const double slowest = turn ? config_.min_turn_rate_rad_s : config_.min_speed_mps;
    const double tolerance = turn ? config_.tolerance_rad : config_.tolerance_m;
    const double stall_step = turn ? deg_to_rad(0.2) : 0.001;
    const double deadline = began + std::abs(amount) / speed + config_.slow_down_s + config_.answer_margin_s;
    double progress = 0.0, last_yaw = from->yaw_rad, moving_mark = progress, mark_s = began;
    const auto period = std::chrono::duration<double>(1.0 / config_.control_hz);
    while (true) {
        double seen_s = 0.0;
        Pose2 at;
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            at = *last_, seen_s = last_odometry_s_;
        }
        if (turn) {
            progress += wrap_angle(at.yaw_rad - last_yaw), last_yaw = at.yaw_rad;  // turns beyond a half turn too
        } else {
            progress = (at.translation() - from->translation()).dot(Eigen::Vector2d(std::cos(from->yaw_rad), std::sin(from->yaw_rad)));
        }
        if (!turn) out.moved_m = progress;
        const double remaining = amount - progress, t = now_s();
        if (std::abs(remaining) <= tolerance) {
            out.completed = true;
            return end(DeviceStatus::Ok, "");
        }
        if (interrupted_.load()) return end(DeviceStatus::Interrupted, "interrupted: stopped");
        if (e_stop_.load()) return end(DeviceStatus::Ok, "the e-stop stopped the base (" + config_.e_stop_topic + ")");
        if (t - seen_s > config_.odometry_timeout_s) return end(DeviceStatus::DeviceLost, lost_words(t - seen_s));
        if (t > deadline) return end(DeviceStatus::Timeout, "the base did not get there in time: stopped");
        if (std::abs(progress - moving_mark) > stall_step) moving_mark = progress, mark_s = t;
        if (t - mark_s > config_.stall_s) {
            // Commanded and not moving: something holds it (a contact, a safety field).
            if (!turn) out.blocked_after_m = std::abs(progress), out.contact_bearing_rad = amount < 0 ? M_PI : 0.0;
            return end(DeviceStatus::Ok, "the base stopped moving: a contact?");
        }
        const double v = std::copysign(std::clamp(std::abs(remaining) / config_.slow_down_s, slowest, speed), remaining);
        turn ? command(0.0, v) : command(v, 0.0);
        std::this_thread::sleep_for(period);
    }
}

}  // namespace nbv::drivers
