#include "nbv/drivers/ros/ros_base.hpp"

#include <actionlib_msgs/GoalID.h>
#include <actionlib_msgs/GoalStatusArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>

#include "nbv/engine/math/angles.hpp"
#include "ros_conversions.hpp"

namespace nbv::drivers {
namespace {

double now_s() { return ros::Time::now().toSec(); }

/// How far a motion got: a turn's angle (beyond a half turn too), a drive's distance along the
/// heading it started with.
struct Progress {
    bool turn;
    Pose2 from;
    double value = 0.0, last_yaw = from.yaw_rad;

    void update(const Pose2& at) {
        if (turn) {
            value += wrap_angle(at.yaw_rad - last_yaw), last_yaw = at.yaw_rad;
        } else {
            value = (at.translation() - from.translation()).dot(Eigen::Vector2d(std::cos(from.yaw_rad), std::sin(from.yaw_rad)));
        }
    }
};

/// Commanded and not moving (under 1 mm / 0.2 deg) for longer than `stall_s`: something holds it.
struct StallWatch {
    double step, stall_s, mark, mark_s;

    bool stalled(double progress, double t) {
        if (std::abs(progress - mark) > step) mark = progress, mark_s = t;
        return t - mark_s > stall_s;
    }
};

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
    if (control == RosBaseControl::Goals) {
        if (goal_topic.empty() || goal_status_topic.empty() || goal_cancel_topic.empty() || goal_frame.empty()) {
            bad("goal_topic, goal_status_topic, goal_cancel_topic and goal_frame must be named");
        }
        if (!(goal_tolerance_m > 0) || !(goal_tolerance_rad > 0) || !(goal_stall_s > 0) || !(goal_margin_s > 0)) {
            bad("goal_tolerance_m, goal_tolerance_rad, goal_stall_s and goal_margin_s must be > 0");
        }
    }
}

struct RosBase::Ros {
    ros::Publisher cmd_vel, goal, cancel;
    ros::Subscriber odom, e_stop, goal_status;
    // Under the base's mutex: each goal's last status (id -> status, text), whether any came, and
    // the goal a motion waits on (empty id: not named by the stack yet).
    std::map<std::string, std::pair<std::uint8_t, std::string>> statuses;
    bool status_seen = false, goal_open = false;
    std::string goal_id;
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
    if (config_.control == RosBaseControl::Goals) {
        ros_->goal = nh.advertise<geometry_msgs::PoseStamped>(config_.goal_topic, 1);
        ros_->cancel = nh.advertise<actionlib_msgs::GoalID>(config_.goal_cancel_topic, 1);
        ros_->goal_status = nh.subscribe<actionlib_msgs::GoalStatusArray>(
            config_.goal_status_topic, 10, [this](const actionlib_msgs::GoalStatusArray::ConstPtr& m) {
                const std::lock_guard<std::mutex> lock(mutex_);
                ros_->status_seen = true;
                for (const actionlib_msgs::GoalStatus& s : m->status_list) ros_->statuses[s.goal_id.id] = {s.status, s.text};
            });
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

MotionResult RosBase::finish(MotionResult out, double began, DeviceStatus status, const std::string& why) {
    if (config_.control == RosBaseControl::Velocity) command(0.0, 0.0);
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (ros_->goal_open) {
            actionlib_msgs::GoalID cancel;  // an empty id cancels every goal
            cancel.id = ros_->goal_id;
            ros_->cancel.publish(cancel);
            ros_->goal_open = false;
        }
    }
    out.status = status, out.reason = why, out.duration_s = now_s() - began;
    return out;
}

std::optional<double> RosBase::odometry_silent(double t) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return t - last_odometry_s_ > config_.odometry_timeout_s ? std::optional<double>(t - last_odometry_s_) : std::nullopt;
}

std::string RosBase::lost_words(double silent_s) const {
    return "no odometry on " + config_.odom_topic + " for " + std::to_string(silent_s) + " s: the base is gone";
}

std::variant<Pose2, MotionResult> RosBase::ready(double began) {
    if (interrupted_.load()) return finish({}, began, DeviceStatus::Interrupted, "interrupted before the motion");
    if (e_stop_.load()) return finish({}, began, DeviceStatus::Ok, "the e-stop is on (" + config_.e_stop_topic + ")");
    // The odometry first: a base that reports none cannot be followed.
    std::optional<Pose2> from;
    for (const double until = began + config_.odometry_timeout_s; !(from = reported());) {
        if (now_s() > until) return finish({}, began, DeviceStatus::Timeout, "the base reports no odometry on " + config_.odom_topic);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (const std::optional<double> silent = odometry_silent(now_s())) {
        return finish({}, began, DeviceStatus::DeviceLost, lost_words(*silent));
    }
    // ... and someone to obey the commands: one sent before ROS joins them is lost, and the base
    // would look blocked.
    const bool goals = config_.control == RosBaseControl::Goals;
    const ros::Publisher& commands = goals ? ros_->goal : ros_->cmd_vel;
    for (const double until = now_s() + config_.odometry_timeout_s; commands.getNumSubscribers() == 0;) {
        if (now_s() > until) {
            return finish({}, began, DeviceStatus::Timeout,
                          "nobody takes the commands on " + (goals ? config_.goal_topic : config_.cmd_vel_topic));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return *from;
}

MotionResult RosBase::move(bool turn, double amount) {
    // A navigation stack turns to a goal's heading the shorter way: a turn of more than 150 deg
    // goes as two goals.
    if (config_.control == RosBaseControl::Goals && turn && std::abs(amount) > deg_to_rad(150.0)) {
        MotionResult first = move(true, 0.5 * amount);
        if (!first.completed) return first;
        MotionResult second = move(true, 0.5 * amount);
        second.duration_s += first.duration_s;
        return second;
    }
    const double began = now_s();
    const std::variant<Pose2, MotionResult> from = ready(began);
    if (const auto* ended = std::get_if<MotionResult>(&from)) return *ended;
    return config_.control == RosBaseControl::Goals ? follow_goal(turn, amount, began, std::get<Pose2>(from))
                                                    : follow_velocity(turn, amount, began, std::get<Pose2>(from));
}

MotionResult RosBase::follow_velocity(bool turn, double amount, double began, const Pose2& from) {
    MotionResult out;
    const double speed = turn ? config_.max_turn_rate_rad_s : config_.max_speed_mps;
    const double slowest = turn ? config_.min_turn_rate_rad_s : config_.min_speed_mps;
    const double tolerance = turn ? config_.tolerance_rad : config_.tolerance_m;
    const double deadline = began + std::abs(amount) / speed + config_.slow_down_s + config_.answer_margin_s;
    Progress progress{turn, from};
    StallWatch stall{turn ? deg_to_rad(0.2) : 0.001, config_.stall_s, 0.0, began};
    const auto period = std::chrono::duration<double>(1.0 / config_.control_hz);
    while (true) {
        double seen_s = 0.0;
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            progress.update(*last_), seen_s = last_odometry_s_;
        }
        if (!turn) out.moved_m = progress.value;
        const double remaining = amount - progress.value, t = now_s();
        if (std::abs(remaining) <= tolerance) {
            out.completed = true;
            return finish(out, began, DeviceStatus::Ok, "");
        }
        if (interrupted_.load()) return finish(out, began, DeviceStatus::Interrupted, "interrupted: stopped");
        if (e_stop_.load()) return finish(out, began, DeviceStatus::Ok, "the e-stop stopped the base (" + config_.e_stop_topic + ")");
        if (t - seen_s > config_.odometry_timeout_s) return finish(out, began, DeviceStatus::DeviceLost, lost_words(t - seen_s));
        if (t > deadline) return finish(out, began, DeviceStatus::Timeout, "the base did not get there in time: stopped");
        if (stall.stalled(progress.value, t)) {
            // Commanded and not moving: something holds it (a contact, a safety field).
            if (!turn) out.blocked_after_m = std::abs(progress.value), out.contact_bearing_rad = amount < 0 ? M_PI : 0.0;
            return finish(out, began, DeviceStatus::Ok, "the base stopped moving: a contact?");
        }
        const double v = std::copysign(std::clamp(std::abs(remaining) / config_.slow_down_s, slowest, speed), remaining);
        turn ? command(0.0, v) : command(v, 0.0);
        std::this_thread::sleep_for(period);
    }
}

MotionResult RosBase::follow_goal(bool turn, double amount, double began, const Pose2& from) {
    MotionResult out;
    const Pose2 goal = from * (turn ? Pose2{0.0, 0.0, amount} : Pose2{amount, 0.0, 0.0});
    // The stack names the goal: ours is the first id its status shows that it did not before
    // (its status list keeps the goals it ended lately).
    std::set<std::string> known;
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& entry : ros_->statuses) known.insert(entry.first);
        ros_->goal_id.clear();
        ros_->goal_open = true;
    }
    geometry_msgs::PoseStamped g;
    g.header.frame_id = config_.goal_frame, g.header.stamp = ros::Time::now();
    g.pose.position.x = goal.x_m, g.pose.position.y = goal.y_m;
    g.pose.orientation = yaw_quaternion(goal.yaw_rad);
    ros_->goal.publish(g);
    // A stack may turn to face a drive's goal first, and back.
    const double travel_s = turn ? std::abs(amount) / config_.max_turn_rate_rad_s
                                 : std::abs(amount) / config_.max_speed_mps + 2.0 * M_PI / config_.max_turn_rate_rad_s;
    const double deadline = began + travel_s + config_.slow_down_s + config_.goal_margin_s;
    Progress progress{turn, from};
    StallWatch stall{turn ? deg_to_rad(0.2) : 0.001, config_.goal_stall_s, 0.0, began};
    const auto period = std::chrono::duration<double>(1.0 / config_.control_hz);
    const auto blocked = [&](const std::string& why) {
        if (!turn) out.blocked_after_m = std::abs(progress.value), out.contact_bearing_rad = amount < 0 ? M_PI : 0.0;
        return finish(out, began, DeviceStatus::Ok, why);
    };
    // The stack ended the goal itself: nothing to cancel.
    const auto ended_by_stack = [&] {
        const std::lock_guard<std::mutex> lock(mutex_);
        ros_->goal_open = false;
    };
    while (true) {
        double seen_s = 0.0;
        std::optional<std::pair<std::uint8_t, std::string>> verdict;
        bool status_seen = false;
        Pose2 at;
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            at = *last_, seen_s = last_odometry_s_, status_seen = ros_->status_seen;
            for (auto it = ros_->statuses.begin(); ros_->goal_id.empty() && it != ros_->statuses.end(); ++it) {
                if (!known.count(it->first)) ros_->goal_id = it->first;
            }
            if (!ros_->goal_id.empty()) verdict = ros_->statuses.at(ros_->goal_id);
        }
        progress.update(at);
        if (!turn) out.moved_m = progress.value;
        const double t = now_s();
        using actionlib_msgs::GoalStatus;
        const std::uint8_t state = verdict ? verdict->first : std::uint8_t{GoalStatus::PENDING};
        const bool there = (at.translation() - goal.translation()).norm() <= config_.goal_tolerance_m &&
                           std::abs(wrap_angle(at.yaw_rad - goal.yaw_rad)) <= config_.goal_tolerance_rad;
        if (state == GoalStatus::SUCCEEDED || (!status_seen && there)) {
            ended_by_stack();
            out.completed = true;
            return finish(out, began, DeviceStatus::Ok, "");
        }
        if (state == GoalStatus::ABORTED || state == GoalStatus::REJECTED || state == GoalStatus::LOST) {
            ended_by_stack();
            return blocked("the navigation stack gave up on the goal: " + verdict->second);
        }
        if (state == GoalStatus::PREEMPTED || state == GoalStatus::RECALLED) {
            ended_by_stack();
            return finish(out, began, DeviceStatus::Ok, "the goal was cancelled on the robot: " + verdict->second);
        }
        if (interrupted_.load()) return finish(out, began, DeviceStatus::Interrupted, "interrupted: the goal cancelled");
        if (e_stop_.load()) return finish(out, began, DeviceStatus::Ok, "the e-stop stopped the base (" + config_.e_stop_topic + ")");
        if (t - seen_s > config_.odometry_timeout_s) return finish(out, began, DeviceStatus::DeviceLost, lost_words(t - seen_s));
        if (t > deadline) return finish(out, began, DeviceStatus::Timeout, "the base did not reach the goal in time: cancelled");
        if (stall.stalled(progress.value, t)) return blocked("the base stood still short of the goal: a contact?");
        std::this_thread::sleep_for(period);
    }
}

}  // namespace nbv::drivers
