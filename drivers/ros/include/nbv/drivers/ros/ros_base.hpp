#pragma once
// A ROS robot's base behind the engine's MobileBase: each motion (a turn in place, a straight
// drive) is driven by velocity commands (geometry_msgs/Twist on `cmd_vel`, the navigation stack's
// convention) and closed on the base's odometry (nav_msgs/Odometry on `odom`, REP 105: the pose of
// base_link in odom); or, on a robot whose navigation stack takes goals (RosBaseControl::Goals),
// sent as the pose where it ends (geometry_msgs/PoseStamped on `move_base_simple/goal`, in the
// odometry's frame) and ended by the stack's verdict (actionlib_msgs/GoalStatusArray on
// `move_base/status`; by the odometry within goal_tolerance where no status comes). A motion ends
// Done where it got there; blocked where the base stops moving while commanded, or the stack gave
// up on the goal (a bumper, a safety field, a wall: a contact ahead, what moved so far); Timeout
// where it takes longer than its time at the speeds plus a margin; DeviceLost where the odometry
// stops coming. An e-stop (std_msgs/Bool true on `e_stop`) stops the base (a goal is cancelled
// on `move_base/cancel`) and refuses motions while it holds; interrupt() stops it within one
// control period. Times are ROS time.
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <variant>

#include "nbv/drivers/ros/ros_node.hpp"
#include "nbv/engine/sensors.hpp"

namespace nbv::drivers {

enum class RosBaseControl {
    Velocity,  ///< Twist on cmd_vel, closed on odom: a base without a navigation stack
    Goals,     ///< each motion's end as a goal to the robot's navigation stack (move_base)
};

struct RosBaseConfig {
    RosBaseControl control = RosBaseControl::Velocity;
    std::string cmd_vel_topic = "cmd_vel";
    std::string odom_topic = "odom";
    std::string e_stop_topic = "e_stop";
    Pose2 start;                          ///< where the robot was placed (the odometry's origin in the map)
    double max_speed_mps = 0.5;           ///< commanded at most (the robot file's base: speeds)
    double max_turn_rate_rad_s = 1.0;
    double min_speed_mps = 0.03;          ///< commanded at least until there (a base's dead band)
    double min_turn_rate_rad_s = 0.05;
    double slow_down_s = 0.5;             ///< the speed falls off in proportion within this time of the goal
    double tolerance_m = 0.003;           ///< a drive is there within this
    double tolerance_rad = 0.003;         ///< a turn likewise
    double control_hz = 50.0;             ///< velocity commands per second
    double stall_s = 0.5;                 ///< commanded, the odometry moved less than 1 mm / 0.2 deg for this long: blocked
    double answer_margin_s = 2.0;         ///< a motion may take its time at the speeds plus this
    double odometry_timeout_s = 1.0;      ///< no odometry for this long: the base is lost
    // With RosBaseControl::Goals:
    std::string goal_topic = "move_base_simple/goal";
    std::string goal_status_topic = "move_base/status";
    std::string goal_cancel_topic = "move_base/cancel";
    std::string goal_frame = "odom";      ///< the odometry's frame, which the goals are computed in
    double goal_tolerance_m = 0.1;        ///< where no status comes: there within this (move_base's default)
    double goal_tolerance_rad = 0.1;      ///< ... and this heading
    double goal_stall_s = 5.0;            ///< a navigation stack may stand still this long (planning, recovering)
    double goal_margin_s = 10.0;          ///< ... and take this longer than the motion at the speeds

    /// Throws std::invalid_argument naming the first value out of range.
    void validate() const;
};

class RosBase final : public MobileBase {
public:
    /// Subscribes and advertises on `node`; throws std::invalid_argument for a bad config.
    RosBase(std::shared_ptr<RosNode> node, RosBaseConfig config);
    ~RosBase() override;
    RosBase(const RosBase&) = delete;
    RosBase& operator=(const RosBase&) = delete;

    MotionResult rotate(double angle_rad) override;
    MotionResult translate(double distance_m) override;
    Pose2 odometry() const override;
    double time_s() const override;  ///< ROS time since this base was made
    void interrupt() override { interrupted_.store(true); }

    /// The odometry's pose as the base reports it (its own odom frame), nullopt before the first.
    std::optional<Pose2> reported() const;

private:
    struct Ros;
    MotionResult move(bool turn, double amount);
    /// The motion ended: the base stopped (a zero Twist; an open goal cancelled) and `out` filled in.
    MotionResult finish(MotionResult out, double began, DeviceStatus status, const std::string& why);
    /// Before a motion: the base's odometry, or the motion's end where it cannot start.
    std::variant<Pose2, MotionResult> ready(double began);
    MotionResult follow_velocity(bool turn, double amount, double began, const Pose2& from);
    MotionResult follow_goal(bool turn, double amount, double began, const Pose2& from);
    /// Seconds since the last odometry at `now_s` where that is beyond the timeout.
    std::optional<double> odometry_silent(double now_s) const;
    std::string lost_words(double silent_s) const;
    void command(double v_mps, double w_rad_s);

    RosBaseConfig config_;
    std::shared_ptr<RosNode> node_;
    std::unique_ptr<Ros> ros_;
    std::atomic<bool> interrupted_{false}, e_stop_{false};
    mutable std::mutex mutex_;
    std::optional<Pose2> first_, last_;
    double last_odometry_s_ = 0.0;  ///< ROS time of the last odometry message's arrival
    double epoch_s_ = 0.0;
};

}  // namespace nbv::drivers
