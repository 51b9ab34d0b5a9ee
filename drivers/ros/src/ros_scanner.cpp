#include "nbv/drivers/ros/ros_scanner.hpp"

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "nbv/engine/math/angles.hpp"
#include "ros_conversions.hpp"
#include "rosi_frames.hpp"
#include "rosi_lines.hpp"
#include "tilt_lines.hpp"

namespace nbv::drivers {

void RosScannerConfig::validate() const {
    const auto bad = [](const std::string& what) { throw std::invalid_argument("ROS scanner: " + what); };
    if (scan_topic.empty() || joint_topic.empty() || joint_name.empty()) bad("scan_topic, joint_topic and joint_name must be named");
    if (angle_source == RosiAngleSource::Tf && base_frame.empty()) bad("base_frame must be named");
    if (!(geometry.alpha_step_rad > 0) || !(geometry.beta_step_rad > 0) || !(geometry.cone_rad > 0)) {
        bad("the geometry's steps and cone must be > 0");
    }
    if (!(image_timeout_s > 0)) bad("image_timeout_s must be > 0");
}

struct RosScanner::Ros {
    ros::Subscriber scan, joint;
    std::mutex mutex;
    std::deque<sensor_msgs::LaserScan::ConstPtr> lines;  ///< since the image was asked for
    JointTrack joint_states;                             ///< the last minute's
    bool collecting = false;
    double since_s = 0.0;  ///< lines whose first value is later than this
    double last_line_s = -1.0;
    int refused = 0;
    RosImageWindow window;  ///< of the image under way, then of the last one
    // With RosiAngleSource::Tf:
    std::unique_ptr<tf2_ros::Buffer> tf;
    std::unique_ptr<tf2_ros::TransformListener> listener;
    std::optional<Eigen::Isometry3d> scanner;  ///< the mount the images are assembled in
    std::string laser_frame;                   ///< the first line's
    std::string tf_error;                      ///< why the last line refused for tf was
    /// A tilting unit's (mount_from_tf found the plane turned about another axis than its beam).
    std::optional<Eigen::Vector3d> tilt_axis;
    Eigen::Isometry3d tilt_ref = Eigen::Isometry3d::Identity();  ///< the laser at the unit's angle 0
    std::vector<double> mount_stamps;  ///< the lines' while mount_from_tf waits
};

RosScanner::RosScanner(std::shared_ptr<RosNode> node, RosScannerConfig config)
    : node_(std::move(node)), config_(std::move(config)), ros_(std::make_unique<Ros>()) {
    config_.validate();
    ros::NodeHandle& nh = node_->handle();
    ros_->scan = nh.subscribe<sensor_msgs::LaserScan>(config_.scan_topic, 400, [this](const sensor_msgs::LaserScan::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->last_line_s = ros::Time::now().toSec();
        if (ros_->collecting && m->header.stamp.toSec() >= ros_->since_s) ros_->lines.push_back(m);
    });
    if (config_.angle_source == RosiAngleSource::Tf) {
        ros_->tf = std::make_unique<tf2_ros::Buffer>(ros::Duration(60.0));
        ros_->listener = std::make_unique<tf2_ros::TransformListener>(*ros_->tf, nh);
        return;
    }
    ros_->joint = nh.subscribe<sensor_msgs::JointState>(config_.joint_topic, 400, [this](const sensor_msgs::JointState::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        if (ros_->joint_states.add(*m, config_.joint_name)) ros_->joint_states.forget_before(60.0);
    });
}

Eigen::Isometry3d RosScanner::mount_from_tf(double wait_s) {
    if (config_.angle_source != RosiAngleSource::Tf) throw std::logic_error("ROS scanner: mount_from_tf without RosiAngleSource::Tf");
    ros::NodeHandle& nh = node_->handle();
    // The laser's frame is the lines' own; two lines a quarter second apart tell how it turns.
    std::vector<double>& stamps = ros_->mount_stamps;
    ros::Subscriber first = nh.subscribe<sensor_msgs::LaserScan>(config_.scan_topic, 50, [this](const sensor_msgs::LaserScan::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        if (ros_->laser_frame.empty()) ros_->laser_frame = m->header.frame_id;
        ros_->mount_stamps.push_back(m->header.stamp.toSec());
    });
    std::string why = "no line on " + config_.scan_topic;
    for (const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
         std::chrono::steady_clock::now() < until; std::this_thread::sleep_for(std::chrono::milliseconds(20))) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        if (ros_->laser_frame.empty()) continue;
        // The newest line tf reaches, and the newest a quarter second or more before it.
        const auto pose_at = [&](double t) { return transform_at(*ros_->tf, config_.base_frame, ros_->laser_frame, ros::Time(t), &why); };
        std::optional<Eigen::Isometry3d> Ta, Tb;
        double tb = 0.0;
        for (auto b = stamps.rbegin(); b != stamps.rend() && !Tb; ++b) Tb = pose_at(tb = *b);
        for (auto a = stamps.rbegin(); Tb && a != stamps.rend() && !Ta; ++a) {
            if (*a <= tb - 0.25) Ta = pose_at(*a);
        }
        if (!Ta || !Tb) continue;
        const std::optional<UnitMotion> motion = unit_motion(*Ta, *Tb);
        if (!motion) {
            why = "the laser did not turn in a quarter second";
            stamps.clear();
            continue;
        }
        if (motion->about_beam) {
            ros_->scanner = rosi_scanner_frame(*Tb);
            if (!ros_->scanner) throw std::runtime_error("ROS scanner: the laser's middle beam (x of " + ros_->laser_frame +
                                                         ") stands within 25 deg of vertical: not a RoSi on a robot");
            return *ros_->scanner;
        }
        ros_->scanner = tilt_scanner_frame(*motion, *Tb);
        if (!ros_->scanner) throw std::runtime_error("ROS scanner: the unit turns about the vertical with its middle beam within 25 deg of it");
        ros_->tilt_axis = motion->axis, ros_->tilt_ref = *Tb;
        return *ros_->scanner;
    }
    throw std::runtime_error("ROS scanner: no tf from " + config_.base_frame + " to the laser that shows how it turns within " +
                             std::to_string(wait_s) + " s (" + why + ")");
}

bool RosScanner::tilting() const {
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    return ros_->tilt_axis.has_value();
}

std::optional<Eigen::Isometry3d> RosScanner::in_scanner_frame(const std::string& frame, double wait_s) {
    for (const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
         std::chrono::steady_clock::now() < until; std::this_thread::sleep_for(std::chrono::milliseconds(20))) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        if (!ros_->scanner) return std::nullopt;
        if (const auto T = transform_at(*ros_->tf, config_.base_frame, frame, ros::Time(0))) return ros_->scanner->inverse() * *T;
    }
    return std::nullopt;
}

RosScanner::~RosScanner() = default;

RosImageWindow RosScanner::last_window() const {
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    return ros_->window;
}

int RosScanner::lines_refused() const {
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    return ros_->refused;
}

void RosScanner::take_lines(const LmsSweep& sweep, std::vector<RosiLine>& lines) {
    // Each waiting line whose values the joint's states surround gets its angles.
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    const JointTrack& q = ros_->joint_states;
    while (!ros_->lines.empty()) {
        const sensor_msgs::LaserScan& m = *ros_->lines.front();
        if (ros_->tf) {
            const TfLine taken = add_angles_from_tf(*ros_->tf, config_.base_frame, m, ros_->scanner, ros_->joint_states, ros_->tf_error);
            // tf for the line's end may still come within a second.
            if (taken == TfLine::NotYet && ros::Time::now().toSec() - line_end_s(m) < 1.0) break;
            if (taken != TfLine::Taken) {
                ++ros_->refused;
                ros_->lines.pop_front();
                continue;
            }
            ros_->joint_states.forget_before(60.0);
        }
        if (!q.reaches(m)) break;  // the joint has not reported past it yet
        if (q.began_after(m)) {  // from before the joint's first state here: no angle to give it
            ros_->lines.pop_front();
            continue;
        }
        const bool fits = line_fits(m, sweep);
        if (fits) {
            lines.push_back(q.with_angles(m));
            if (lines.size() == 1) ros_->window.first_line_s = m.header.stamp.toSec();
            ros_->window.last_line_s = m.header.stamp.toSec();
        }
        ros_->refused += !fits;
        ros_->lines.pop_front();
    }
}

bool RosScanner::take_tilt_lines(TiltSweep& sweep) {
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    while (!ros_->lines.empty()) {
        const sensor_msgs::LaserScan& m = *ros_->lines.front();
        const LinePoses poses = line_poses_from_tf(*ros_->tf, config_.base_frame, m, &ros_->tf_error);
        // tf for the line's end may still come within a second.
        if (poses.outcome == TfLine::NotYet && ros::Time::now().toSec() - line_end_s(m) < 1.0) return false;
        if (poses.outcome != TfLine::Taken) {
            ++ros_->refused;
            ros_->lines.pop_front();
            continue;
        }
        if (sweep.add(m, poses.begin, poses.end)) return true;
        if (sweep.lines() == 1) ros_->window.first_line_s = m.header.stamp.toSec();
        ros_->window.last_line_s = m.header.stamp.toSec();
        ros_->lines.pop_front();
    }
    return false;
}

Acquisition RosScanner::acquire() {
    Acquisition out;
    const auto fail = [&](DeviceStatus s, const std::string& why) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->collecting = false;
        ros_->lines.clear();
        out.status = s, out.detail = why;
        return out;
    };
    if (interrupted_.load()) return fail(DeviceStatus::Interrupted, "interrupted before the image began");
    const double began = ros::Time::now().toSec();
    {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->lines.clear();
        ros_->collecting = true, ros_->since_s = began;
        ros_->window = {};
    }
    std::optional<TiltSweep> tilt;
    {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        if (ros_->tilt_axis) tilt.emplace(*ros_->scanner, *ros_->tilt_axis, ros_->tilt_ref, 0.5 * config_.geometry.alpha_step_rad);
    }
    const LmsSweep sweep = LmsSweep::for_geometry(config_.geometry);
    const double turn = kPi + config_.geometry.beta_step_rad;
    std::vector<RosiLine> lines;
    double first_mid = 0.0;  // the first line's angle: the turn is counted from it
    while (true) {
        if (interrupted_.load()) return fail(DeviceStatus::Interrupted, "interrupted during the image: discarded");
        const double now = ros::Time::now().toSec();
        if (now - began > config_.image_timeout_s) {
            std::ostringstream w;
            const std::lock_guard<std::mutex> lock(ros_->mutex);
            w << (tilt ? "no whole stroke within " : "no half turn within ") << config_.image_timeout_s << " s ("
              << (tilt ? tilt->lines() : static_cast<int>(lines.size())) << " lines with angles on "
              << config_.scan_topic << ", ";
            if (ros_->tf) {
                w << "the angles from tf " << config_.base_frame << " -> the laser"
                  << (ros_->tf_error.empty() ? "" : " (last refusal: " + ros_->tf_error + ")");
            } else {
                w << ros_->joint_states.size() << " states of '" << config_.joint_name << "' on " << config_.joint_topic;
            }
            w << (ros_->refused ? ", " + std::to_string(ros_->refused) + " lines refused" : "") << ")";
            ros_->collecting = false;
            out.status = DeviceStatus::Timeout, out.detail = w.str();
            return out;
        }
        if (tilt) {
            if (take_tilt_lines(*tilt)) break;
        } else {
            take_lines(sweep, lines);
            if (!lines.empty()) first_mid = lines.front().mid_axis_rad();
            if (!lines.empty() && std::abs(lines.back().mid_axis_rad() - first_mid) >= turn) break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->collecting = false;
        ros_->lines.clear();
    }
    out.image = tilt ? tilt->image(config_.geometry) : assemble_rosi_image(lines, config_.geometry, config_.mount);
    out.image.stamp_s = ros::Time::now().toSec();
    return out;
}

}  // namespace nbv::drivers
