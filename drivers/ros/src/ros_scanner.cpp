#include "nbv/drivers/ros/ros_scanner.hpp"

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "nbv/engine/math/angles.hpp"
#include "rosi_lines.hpp"

namespace nbv::drivers {

void RosScannerConfig::validate() const {
    const auto bad = [](const std::string& what) { throw std::invalid_argument("ROS scanner: " + what); };
    if (scan_topic.empty() || joint_topic.empty() || joint_name.empty()) bad("scan_topic, joint_topic and joint_name must be named");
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
    ros_->joint = nh.subscribe<sensor_msgs::JointState>(config_.joint_topic, 400, [this](const sensor_msgs::JointState::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        if (ros_->joint_states.add(*m, config_.joint_name)) ros_->joint_states.forget_before(60.0);
    });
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
            w << "no half turn within " << config_.image_timeout_s << " s (" << lines.size() << " lines with angles on "
              << config_.scan_topic << ", " << ros_->joint_states.size() << " states of '" << config_.joint_name << "' on "
              << config_.joint_topic << (ros_->refused ? ", " + std::to_string(ros_->refused) + " lines refused" : "") << ")";
            ros_->collecting = false;
            out.status = DeviceStatus::Timeout, out.detail = w.str();
            return out;
        }
        take_lines(sweep, lines);
        if (!lines.empty()) first_mid = lines.front().mid_axis_rad();
        if (!lines.empty() && std::abs(lines.back().mid_axis_rad() - first_mid) >= turn) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->collecting = false;
        ros_->lines.clear();
    }
    out.image = assemble_rosi_image(lines, config_.geometry, config_.mount);
    out.image.stamp_s = ros::Time::now().toSec();
    return out;
}

}  // namespace nbv::drivers
