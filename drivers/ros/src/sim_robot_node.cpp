#include "nbv/drivers/ros/sim_robot_node.hpp"

#include <actionlib_msgs/GoalID.h>
#include <actionlib_msgs/GoalStatusArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <stdexcept>
#include <thread>

#include "nbv/drivers/sim/ray_caster.hpp"
#include "nbv/drivers/sim/segment_odometry.hpp"
#include "nbv/engine/acquisition/rosi_assembly.hpp"
#include "goal_follower.hpp"
#include "nbv/drivers/ros/urdf_robot.hpp"
#include "nbv/engine/math/angles.hpp"
#include "ros_conversions.hpp"

namespace nbv::drivers {
namespace {

/// The LaserScan's frame in the unit's turning frame (the engine's scanner frame at angle 0). A
/// RoSi's: its x the middle beam, along the axis (z); its -y the first value's direction (x, up at
/// angle 0). A nodding unit's: the plane level, x forward (z), z up (x), y left (-y).
Eigen::Isometry3d laser_in_turning_frame(SimUnit unit) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear().col(0) = Eigen::Vector3d::UnitZ();
    if (unit == SimUnit::Nodding) {
        T.linear().col(1) = -Eigen::Vector3d::UnitY();
        T.linear().col(2) = Eigen::Vector3d::UnitX();
        return T;
    }
    T.linear().col(1) = -Eigen::Vector3d::UnitX();
    T.linear().col(2) = -Eigen::Vector3d::UnitY();
    return T;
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
    ros::Subscriber cmd_vel, goal, cancel;
    ros::Publisher odom, truth, scan, joint, image, info, goal_status, cloud;
    tf2_ros::TransformBroadcaster tf;
    tf2_ros::StaticTransformBroadcaster static_tf;
    std::mutex mutex;
    std::mutex moving;  ///< the base's motion against the camera's picture (which reads the true pose)
    std::mutex pose_mutex;
    Pose2 true_pose;    ///< as the last tick left it, for the RoSi's lines (which must not wait)
    double v = 0.0, w = 0.0, command_s = -1e9;  ///< the last command and when it came
    double applied_v = 0.0, applied_w = 0.0;
    // The navigation goal (under `mutex`): followed while `follower` holds one; `status` is the
    // last goal's, as move_base reports it.
    std::optional<GoalFollower> follower;
    std::optional<actionlib_msgs::GoalStatus> status;
    int goals = 0;
    long ticks = 0;

    void end_goal(std::uint8_t how, const std::string& text) {
        follower.reset();
        status->status = how, status->text = text;
    }
    /// A new goal (in the robot's odom frame, else rejected) replaces the one followed.
    void take_goal(const geometry_msgs::PoseStamped& m, const SimRobotNodeConfig& config, const std::string& ns) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (follower) end_goal(actionlib_msgs::GoalStatus::PREEMPTED, "a newer goal came");
        actionlib_msgs::GoalStatus s;
        s.goal_id.stamp = ros::Time::now();
        s.goal_id.id = ns + "/sim_goal_" + std::to_string(++goals);
        status = s;
        if (!m.header.frame_id.empty() && m.header.frame_id != config.odom_frame) {
            return end_goal(actionlib_msgs::GoalStatus::REJECTED,
                            "goal in frame '" + m.header.frame_id + "': this robot takes goals in '" + config.odom_frame + "'");
        }
        const Pose2 goal{m.pose.position.x, m.pose.position.y, yaw_of(m.pose.orientation)};
        if (!goal.translation().allFinite() || !std::isfinite(goal.yaw_rad)) {
            return end_goal(actionlib_msgs::GoalStatus::REJECTED, "the goal is not a finite pose");
        }
        GoalFollowerLimits limits;
        limits.max_speed_mps = config.max_speed_mps, limits.max_turn_rate_rad_s = config.max_turn_rate_rad_s;
        follower.emplace(goal, limits);
        status->status = actionlib_msgs::GoalStatus::ACTIVE;
    }
};

SimRobotNode::SimRobotNode(std::shared_ptr<RosNode> node, SimulatedRobot& sim, const WorldMesh& world,
                           const RobotDescription& robot, SimRobotNodeConfig config)
    : node_(std::move(node)),
      sim_(sim),
      world_(world),
      T_robot_scanner_(robot.T_robot_scanner),
      camera_(robot.camera),
      config_(std::move(config)),
      ros_(std::make_unique<Ros>()) {
    if (!(config_.line_hz >= 1 && config_.line_hz <= 200) || !(config_.turn_period_s > 0) ||
        !(config_.range_noise_m >= 0) || !(config_.max_range_m > 0) || !(config_.camera_hz >= 0 && config_.camera_hz <= 30)) {
        throw std::invalid_argument("simulated ROS robot: line_hz must be in [1, 200], turn_period_s and max_range_m > 0");
    }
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
    ros_->goal = nh.subscribe<geometry_msgs::PoseStamped>(config_.goal_topic, 5, [this](const geometry_msgs::PoseStamped::ConstPtr& m) {
        ros_->take_goal(*m, config_, node_->handle().getNamespace());
    });
    ros_->cancel = nh.subscribe<actionlib_msgs::GoalID>(config_.goal_cancel_topic, 5, [this](const actionlib_msgs::GoalID::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        // An empty id cancels every goal (actionlib's convention), else only the one it names.
        if (ros_->follower && (m->id.empty() || m->id == ros_->status->goal_id.id)) {
            ros_->end_goal(actionlib_msgs::GoalStatus::PREEMPTED, "cancelled");
        }
    });
    ros_->goal_status = nh.advertise<actionlib_msgs::GoalStatusArray>(config_.goal_status_topic, 5);
    ros_->odom = nh.advertise<nav_msgs::Odometry>(config_.odom_topic, 20);
    ros_->truth = nh.advertise<nav_msgs::Odometry>(config_.truth_topic, 20);
    ros_->scan = nh.advertise<sensor_msgs::LaserScan>(config_.scan_topic, 200);
    ros_->cloud = nh.advertise<sensor_msgs::PointCloud2>(config_.cloud_topic, 2);
    ros_->joint = nh.advertise<sensor_msgs::JointState>(config_.joint_topic, 200);
    ros_->true_pose = sim_.true_pose();
    odometry_ = std::make_unique<SegmentOdometry>(config_.odometry, sim_.base().odometry(), config_.seed);
    ros_->image = nh.advertise<sensor_msgs::Image>(config_.image_topic, 2);
    ros_->info = nh.advertise<sensor_msgs::CameraInfo>(config_.info_topic, 2);
    // The sensors' mounts, as a robot's URDF gives them to robot_state_publisher: the unit on the
    // base, the laser on the unit's turning frame (the turn itself goes on tf with each line), the
    // camera on the unit.
    const ros::Time now = ros::Time::now();
    ros_->static_tf.sendTransform(std::vector<geometry_msgs::TransformStamped>{
        transform_message(T_robot_scanner_, config_.base_frame, config_.rosi_base_frame, now),
        transform_message(laser_in_turning_frame(config_.unit), config_.rosi_link_frame, config_.laser_frame, now),
        transform_message(robot.T_scanner_camera, config_.rosi_base_frame, config_.camera_frame, now)});
    // And the URDF itself, as a robot's launch file sets it for robot_state_publisher.
    const RobotUrdfFrames frames{config_.base_frame, config_.rosi_base_frame, config_.rosi_link_frame,
                                 config_.joint_name, config_.laser_frame,     config_.camera_frame};
    const bool nodding = config_.unit == SimUnit::Nodding;
    nh.setParam("robot_description", robot_urdf(robot, frames, laser_in_turning_frame(config_.unit),
                                                nodding ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ(),
                                                nodding ? config_.nod_amplitude_rad : 0.0));
}

SimRobotNode::~SimRobotNode() = default;

void SimRobotNode::tick(double dt) {
    double v = 0.0, w = 0.0;
    bool following = false;
    {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        if (ros::Time::now().toSec() - ros_->command_s <= config_.command_timeout_s) {
            v = ros_->v, w = ros_->w;
        } else if (ros_->follower) {
            const GoalCommand c = ros_->follower->step(odometry_->pose(), dt);
            if (c.arrived) ros_->end_goal(actionlib_msgs::GoalStatus::SUCCEEDED, "arrived");
            v = c.v_mps, w = c.w_rad_s, following = !c.arrived;
        }
    }
    // The robot's own limits: faster commands are driven at its top speed.
    v = std::clamp(v, -config_.max_speed_mps, config_.max_speed_mps);
    w = std::clamp(w, -config_.max_turn_rate_rad_s, config_.max_turn_rate_rad_s);
    const std::lock_guard<std::mutex> moving(ros_->moving);
    ros_->applied_v = ros_->applied_w = 0.0;
    double turned = 0.0, driven = 0.0;
    if (w != 0.0 && sim_.base().rotate(w * dt).completed) ros_->applied_w = w, turned = w * dt;
    if (v != 0.0) {
        const MotionResult r = sim_.base().translate(v * dt);
        if (r.completed) {
            ros_->applied_v = v;
        } else {
            contacts_.fetch_add(1);
            const std::lock_guard<std::mutex> lock(ros_->mutex);
            if (following && ros_->follower) ros_->end_goal(actionlib_msgs::GoalStatus::ABORTED, "blocked: a contact");
        }
        driven = std::copysign(r.moved_m, v);
    }
    odometry_->step(driven, turned);  // neither: the segment ends
    const std::lock_guard<std::mutex> lock(ros_->pose_mutex);
    ros_->true_pose = sim_.true_pose();
}

void SimRobotNode::publish() {
    const ros::Time t = ros::Time::now();
    const Pose2 odom = odometry_->pose();
    ros_->odom.publish(odometry_message(odom, config_.odom_frame, config_.base_frame, t, ros_->applied_v, ros_->applied_w));
    ros_->truth.publish(odometry_message(sim_.true_pose(), config_.world_frame, config_.base_frame, t, ros_->applied_v, ros_->applied_w));
    ros_->tf.sendTransform(transform_message(odom.to_isometry(), config_.odom_frame, config_.base_frame, t));
    // The goal's status ten times a second, as move_base's action server sends it.
    if (ros_->ticks++ % std::max(1L, std::lround(config_.rate_hz / 10.0)) != 0) return;
    actionlib_msgs::GoalStatusArray statuses;
    statuses.header.stamp = t;
    {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        if (ros_->status) statuses.status_list.push_back(*ros_->status);
    }
    ros_->goal_status.publish(statuses);
}

void SimRobotNode::scan_lines(const std::atomic<bool>& stop) {
    const RayCaster caster(world_);
    std::mt19937_64 rng(config_.seed);
    std::normal_distribution<double> noise(0.0, config_.range_noise_m);
    constexpr int kValues = 181;  // -90 .. +90 deg at 1 deg
    const double line_s = 1.0 / config_.line_hz;
    const double value_s = line_s / 360.0;  // the mirror turns a degree in 1/360 of its turn
    const double t0 = ros::Time::now().toSec();
    const auto beta_at = [&](double t) { return 2.0 * kPi * (t - t0) / config_.turn_period_s; };
    const bool nodding = config_.unit == SimUnit::Nodding;
    const double P = config_.nod_period_s;
    const auto nod_at = [&](double t) { return config_.nod_amplitude_rad * std::sin(2.0 * kPi * (t - t0) / P); };
    const Eigen::Matrix3d L = laser_in_turning_frame(config_.unit).linear();
    // Value j of a line at time t: its ray (origin, direction) in the scanner frame.
    const auto ray = [&](int j, double t) -> std::pair<Eigen::Vector3d, Eigen::Vector3d> {
        const double a = j * deg_to_rad(1.0);  // the LMS's angle: 0 .. 180 deg
        if (nodding) {
            const double b = a - 0.5 * kPi;    // the LaserScan's: -90 .. +90 deg
            return {Eigen::Vector3d::Zero(), Eigen::AngleAxisd(nod_at(t), Eigen::Vector3d::UnitY()) * L *
                                                 Eigen::Vector3d(std::cos(b), std::sin(b), 0.0)};
        }
        const double beta = beta_at(t);
        const Eigen::Vector3d o = mounted_point(RosiMount{}, a, beta, 0.0);
        return {o, (mounted_point(RosiMount{}, a, beta, 1.0) - o).normalized()};
    };
    // Which sweep a time is in: a half turn, or a stroke between the nod's ends (at P/4 + k P/2).
    const auto sweep_of = [&](double t) {
        return std::lround(nodding ? std::floor((t - t0 - 0.25 * P) / (0.5 * P)) : std::floor(beta_at(t) / kPi));
    };
    sensor_msgs::LaserScan line;
    line.header.frame_id = config_.laser_frame;
    line.angle_min = static_cast<float>(-0.5 * kPi), line.angle_max = static_cast<float>(0.5 * kPi);
    line.angle_increment = static_cast<float>(deg_to_rad(1.0));
    line.time_increment = static_cast<float>(value_s), line.scan_time = static_cast<float>(line_s);
    line.range_min = 0.1f, line.range_max = static_cast<float>(config_.max_range_m);
    line.ranges.resize(kValues), line.intensities.resize(kValues);
    sensor_msgs::JointState joint;
    joint.name = {config_.joint_name};
    joint.position = {0.0};
    // Each half turn's points in base_link, as an assembler sends its sweep, stamped at its end.
    std::vector<std::pair<Eigen::Vector3f, float>> sweep;
    long half_turn = sweep_of(t0);
    // Every line of the mirror's turns, each at its own time: a late thread sends the ones it owes
    // (the LMS never skips a line), none is lost to a busy machine.
    for (double start = t0; !stop.load() && node_->ok(); start += line_s) {
        const double wait_s = start + line_s - ros::Time::now().toSec();
        if (wait_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
        Eigen::Isometry3d T;
        {
            const std::lock_guard<std::mutex> lock(ros_->pose_mutex);
            T = ros_->true_pose.to_isometry(world_.floor_z()) * T_robot_scanner_;
        }
        for (int j = 0; j < kValues; ++j) {
            const auto [o, d] = ray(j, start + j * value_s);
            const auto hit = caster.cast((T * o).cast<float>(), (T.linear() * d).cast<float>(), static_cast<float>(config_.max_range_m));
            line.ranges[j] = hit ? static_cast<float>(std::round((hit->distance_m + noise(rng)) * 1000.0) / 1000.0)
                                 : std::numeric_limits<float>::infinity();
            line.intensities[j] = hit ? std::clamp(caster.remission(*hit), 0.0f, 1.0f) : 0.0f;
            if (hit) sweep.push_back({(T_robot_scanner_ * (o + line.ranges[j] * d)).cast<float>(), line.intensities[j]});
        }
        if (const long turn = sweep_of(start + line_s); turn != half_turn) {
            half_turn = turn;
            if (ros_->cloud.getNumSubscribers() > 0) publish_sweep(sweep, start + kValues * value_s);
            sweep.clear();
        }
        line.header.stamp = joint.header.stamp = ros::Time(start);
        joint.position[0] = nodding ? nod_at(start) : std::fmod(beta_at(start), 2.0 * kPi);  // a revolute joint's angle, wrapping
        ros_->joint.publish(joint);
        // ... and the turn in tf, as robot_state_publisher sends a revolute joint's.
        const Eigen::Vector3d axis = nodding ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
        ros_->tf.sendTransform(transform_message(Eigen::Isometry3d(Eigen::AngleAxisd(joint.position[0], axis)), config_.rosi_base_frame,
                                                 config_.rosi_link_frame, line.header.stamp));
        ros_->scan.publish(line);
        ++line.header.seq;
    }
}

void SimRobotNode::publish_sweep(const std::vector<std::pair<Eigen::Vector3f, float>>& points, double end_s) {
    sensor_msgs::PointCloud2 cloud;
    cloud.header.frame_id = config_.base_frame, cloud.header.stamp = ros::Time(end_s);
    sensor_msgs::PointCloud2Modifier modifier(cloud);
    modifier.setPointCloud2Fields(4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z", 1,
                                  sensor_msgs::PointField::FLOAT32, "intensity", 1, sensor_msgs::PointField::FLOAT32);
    modifier.resize(points.size());
    sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z"), intensity(cloud, "intensity");
    for (const auto& [p, r] : points) *x = p.x(), *y = p.y(), *z = p.z(), *intensity = r, ++x, ++y, ++z, ++intensity;
    ros_->cloud.publish(cloud);
}

void SimRobotNode::take_pictures(const std::atomic<bool>& stop) {
    sensor_msgs::CameraInfo info;
    info.header.frame_id = config_.camera_frame;
    info.width = static_cast<std::uint32_t>(camera_.width_px), info.height = static_cast<std::uint32_t>(camera_.height_px);
    info.distortion_model = "plumb_bob";
    info.D = {0.0, 0.0, 0.0, 0.0, 0.0};
    info.K = {camera_.fx_px, 0.0, camera_.cx_px, 0.0, camera_.fy_px, camera_.cy_px, 0.0, 0.0, 1.0};
    info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    info.P = {camera_.fx_px, 0.0, camera_.cx_px, 0.0, 0.0, camera_.fy_px, camera_.cy_px, 0.0, 0.0, 0.0, 1.0, 0.0};
    sensor_msgs::Image image;
    image.header.frame_id = config_.camera_frame;
    image.encoding = "rgb8";
    ros::WallRate rate(config_.camera_hz);
    while (!stop.load() && node_->ok()) {
        RgbImage picture;
        ros::Time taken;
        {
            const std::lock_guard<std::mutex> moving(ros_->moving);
            taken = ros::Time::now();
            picture = sim_.camera().capture();
        }
        image.header.stamp = info.header.stamp = taken;
        image.width = static_cast<std::uint32_t>(picture.width), image.height = static_cast<std::uint32_t>(picture.height);
        image.step = 3u * image.width;
        image.data = std::move(picture.rgb);
        ros_->info.publish(info);
        ros_->image.publish(image);
        rate.sleep();
    }
}

void SimRobotNode::run(const std::atomic<bool>& stop) {
    std::thread rosi([&] { scan_lines(stop); });
    std::thread camera;
    if (config_.camera_hz > 0) camera = std::thread([&] { take_pictures(stop); });
    ros::WallRate rate(config_.rate_hz);
    const double dt = 1.0 / config_.rate_hz;
    while (!stop.load() && node_->ok()) {
        tick(dt);
        publish();
        rate.sleep();
    }
    rosi.join();
    if (camera.joinable()) camera.join();
}

}  // namespace nbv::drivers
