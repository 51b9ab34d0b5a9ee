#pragma once
// A ROS robot's base behind the engine's MobileBase: each motion (a turn in place, a straight
// drive) is driven by velocity commands (geometry_msgs/Twist on `cmd_vel`, the navigation stack's
// convention) and closed on the base's odometry (nav_msgs/Odometry on `odom`, REP 105: the pose of
// base_link in odom). A motion ends Done where the odometry reached it; blocked where the odometry
// stops moving while commanded (a bumper, a safety field, a wall: a contact ahead, what moved so
// far); Timeout where it takes longer than its time at the speeds plus a margin; DeviceLost where
// the odometry stops coming. An e-stop (std_msgs/Bool true on `e_stop`) stops the base and refuses
// motions while it holds; interrupt() stops it within one control period. Times are ROS time.
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "nbv/drivers/ros/ros_node.hpp"
#include "nbv/engine/sensors.hpp"

namespace nbv::drivers {

struct RosBaseConfig {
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
