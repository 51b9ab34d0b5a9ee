#pragma once
// The simulated robot as a ROS robot. Its base obeys velocity commands
// (geometry_msgs/Twist on `cmd_vel`; a command older than command_timeout_s counts as zero, as a
// base's watchdog does), moves the simulator's base by them at rate_hz with its collision check
// (a contact stops it where it touches), and publishes its odometry (nav_msgs/Odometry on `odom`
// and tf odom -> base_link, REP 105). Its truth is published only on `truth` (nav_msgs/Odometry
// in the world's frame), for evaluation. Its odometry drifts as the in-process base's does per
// motion (SegmentOdometry: each run of ticks of one kind is one motion's errors); `sim` should
// have a noise-free odometry of its own.
// It also takes navigation goals, as a robot running move_base does: geometry_msgs/PoseStamped
// on `move_base_simple/goal` in its odom frame, reached by a turn, a straight drive and a turn
// (goal_follower.hpp), their status as actionlib_msgs/GoalStatusArray on `move_base/status`
// (ACTIVE, then SUCCEEDED, ABORTED where a contact stops it, PREEMPTED by a newer goal or an
// actionlib_msgs/GoalID on `move_base/cancel`, REJECTED in another frame); a fresh cmd_vel
// command overrides a goal while it comes.
// Its RoSi publishes what a SICK LMS200 on a turning unit does on ROS: sensor_msgs/LaserScan
// lines on `scan` (frame `laser`, -90 to +90 deg at 1 deg, 75 lines a second, each value's time
// by time_increment, ranges with the sensor's noise, no echo as +inf, remission as intensities)
// and the unit's angle as sensor_msgs/JointState on `joint_states` (joint `rosi_joint`, one
// state at each line's first value, and as tf rosi_base -> rosi_link, the turn about z), cast
// into the world from where the robot truly stands. Static tf holds the mounts: base_link ->
// rosi_base (the robot's scanner mount), rosi_link -> laser, rosi_base -> camera; the
// `robot_description` parameter the robot's URDF (urdf_robot.hpp: its body, its outline and these
// frames), as a robot's launch file sets it. Each half
// turn's points go on `cloud` too (sensor_msgs/PointCloud2, x y z intensity in base_link, stamped
// at the sweep's end), as an assembler (laser_assembler) sends them, while anyone listens.
// Its camera publishes sensor_msgs/Image (rgb8, an ideal pinhole: as rectified) on
// `camera/image_rect_color` with its sensor_msgs/CameraInfo on `camera/camera_info`.
#include <atomic>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "nbv/drivers/ros/ros_node.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_mesh.hpp"

namespace nbv::drivers {

enum class SimUnit { Rosi, Nodding };

struct SimRobotNodeConfig {
    std::string cmd_vel_topic = "cmd_vel";
    std::string goal_topic = "move_base_simple/goal";
    std::string goal_status_topic = "move_base/status";
    std::string goal_cancel_topic = "move_base/cancel";
    std::string odom_topic = "odom";
    std::string truth_topic = "truth";
    std::string odom_frame = "odom";
    std::string base_frame = "base_link";
    std::string world_frame = "world";  ///< the truth's
    double rate_hz = 50.0;
    double command_timeout_s = 0.5;
    OdometryNoise odometry;             ///< the robot file's
    double max_speed_mps = 1.0;         ///< faster commands are driven at this (the robot file's)
    double max_turn_rate_rad_s = 1.5708;
    // The RoSi:
    std::string scan_topic = "scan";
    std::string cloud_topic = "cloud";  ///< each half turn's points as an assembler's sweep
    std::string joint_topic = "joint_states";
    std::string joint_name = "rosi_joint";
    std::string laser_frame = "laser";
    std::string rosi_base_frame = "rosi_base";  ///< the unit on the base (the engine's scanner frame)
    std::string rosi_link_frame = "rosi_link";  ///< the unit's turning frame: rosi_base turned about z
    double line_hz = 75.0;              ///< the LMS200's lines at 1 deg
    double turn_period_s = 9.6;         ///< a full turn of the unit: at 75 lines a second, a line per 0.5 deg
    /// The unit: a RoSi (its plane turned about the middle beam) or a nodding one: the LMS's plane
    /// level at angle 0 (its lines from right to left across the forward direction), tilted about
    /// the scanner's y (right) as angle amplitude * sin(2 pi t / nod_period_s), `rosi_joint` a
    /// revolute joint about y, a sweep on `cloud` per stroke.
    SimUnit unit = SimUnit::Rosi;
    double nod_amplitude_rad = 0.8726646;  ///< 50 deg: the plane from 50 deg down to 50 deg up
    double nod_period_s = 4.0;             ///< up and down: a stroke in 2 s, 150 lines, one per 0.67 deg
    double range_noise_m = 0.01;        ///< sigma, then the LMS's 1 mm steps
    double max_range_m = 8.0;
    // The camera:
    std::string image_topic = "camera/image_rect_color";
    std::string info_topic = "camera/camera_info";
    std::string camera_frame = "camera";
    double camera_hz = 2.0;             ///< images a second (0: no camera)
    std::uint64_t seed = 1;
};

class SimRobotNode {
public:
    /// `world` and `robot` as `sim` was made with (the RoSi's rays, the scanner's mount).
    SimRobotNode(std::shared_ptr<RosNode> node, SimulatedRobot& sim, const WorldMesh& world, const RobotDescription& robot,
                 SimRobotNodeConfig config = {});
    ~SimRobotNode();
    SimRobotNode(const SimRobotNode&) = delete;
    SimRobotNode& operator=(const SimRobotNode&) = delete;

    /// Runs the base and the RoSi until `stop` is set or ROS shuts down.
    void run(const std::atomic<bool>& stop);
    /// Ticks in which the collision check stopped a commanded drive (so far).
    long contacts() const { return contacts_.load(); }

private:
    struct Ros;
    void tick(double dt_s);
    void publish();
    void scan_lines(const std::atomic<bool>& stop);  ///< the RoSi's thread
    void publish_sweep(const std::vector<std::pair<Eigen::Vector3f, float>>& points, double end_s);
    void take_pictures(const std::atomic<bool>& stop);  ///< the camera's thread

    std::shared_ptr<RosNode> node_;
    SimulatedRobot& sim_;
    const WorldMesh& world_;
    Eigen::Isometry3d T_robot_scanner_;
    PinholeCamera camera_;
    SimRobotNodeConfig config_;
    std::unique_ptr<Ros> ros_;
    std::atomic<long> contacts_{0};
    std::unique_ptr<class SegmentOdometry> odometry_;  ///< what the base reports
};

}  // namespace nbv::drivers
