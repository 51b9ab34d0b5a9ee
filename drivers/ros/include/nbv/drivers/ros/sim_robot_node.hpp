#pragma once
// The simulated robot as a ROS robot (its base so far): it obeys velocity commands
// (geometry_msgs/Twist on `cmd_vel`; a command older than command_timeout_s counts as zero, as a
// base's watchdog does), moves the simulator's base by them at rate_hz with its collision check
// (a contact stops it where it touches), and publishes its odometry (nav_msgs/Odometry on `odom`
// and tf odom -> base_link, REP 105). Its truth is published only on `truth` (nav_msgs/Odometry
// in the world's frame), for evaluation. The odometry's noise is the simulator's per motion, and
// each tick is one motion: it drifts less over a drive than one motion of the same length does.
#include <atomic>
#include <memory>
#include <string>

#include "nbv/drivers/ros/ros_node.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"

namespace nbv::drivers {

struct SimRobotNodeConfig {
    std::string cmd_vel_topic = "cmd_vel";
    std::string odom_topic = "odom";
    std::string truth_topic = "truth";
    std::string odom_frame = "odom";
    std::string base_frame = "base_link";
    std::string world_frame = "world";  ///< the truth's
    double rate_hz = 50.0;
    double command_timeout_s = 0.5;
    double max_speed_mps = 1.0;         ///< faster commands are driven at this (the robot file's)
    double max_turn_rate_rad_s = 1.5708;
};

class SimRobotNode {
public:
    SimRobotNode(std::shared_ptr<RosNode> node, SimulatedRobot& sim, SimRobotNodeConfig config = {});
    ~SimRobotNode();
    SimRobotNode(const SimRobotNode&) = delete;
    SimRobotNode& operator=(const SimRobotNode&) = delete;

    /// Runs the base until `stop` is set or ROS shuts down.
    void run(const std::atomic<bool>& stop);
    /// Ticks in which the collision check stopped a commanded drive (so far).
    long contacts() const { return contacts_.load(); }

private:
    struct Ros;
    void tick(double dt_s);
    void publish();

    std::shared_ptr<RosNode> node_;
    SimulatedRobot& sim_;
    SimRobotNodeConfig config_;
    std::unique_ptr<Ros> ros_;
    std::atomic<long> contacts_{0};
};

}  // namespace nbv::drivers
