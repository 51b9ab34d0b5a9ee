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

namespace nbv::drivers {
namespace {

struct JointSample {
    double t_s = 0.0;
    double angle_rad = 0.0;  ///< unwrapped
};

/// The line's values with each one's axis angle, interpolated between the joint's states `q`
/// (which surround the line's values: the caller checked).
RosiLine with_angles(const sensor_msgs::LaserScan& m, const std::deque<JointSample>& q) {
    RosiLine line;
    line.range_m.resize(m.ranges.size());
    line.axis_rad.resize(m.ranges.size());
    if (m.intensities.size() == m.ranges.size()) line.remission.resize(m.ranges.size());
    const double t0 = m.header.stamp.toSec(), dt = m.time_increment;
    std::size_t k = 0;  // q[k].t_s <= t < q[k + 1].t_s
    for (std::size_t j = 0; j < m.ranges.size(); ++j) {
        const double t = t0 + dt * static_cast<double>(j);
        while (k + 2 < q.size() && q[k + 1].t_s <= t) ++k;
        const double span = q[k + 1].t_s - q[k].t_s, u = span > 0 ? (t - q[k].t_s) / span : 0.0;
        line.axis_rad[j] = q[k].angle_rad + u * (q[k + 1].angle_rad - q[k].angle_rad);
        const float r = m.ranges[j];
        line.range_m[j] = std::isfinite(r) && r <= m.range_max && r >= m.range_min ? r : std::nanf("");
        if (!line.remission.empty()) line.remission[j] = std::clamp(m.intensities[j], 0.0f, 1.0f);
    }
    return line;
}

}  // namespace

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
    std::deque<JointSample> joint_states;                ///< the last seconds'
    bool collecting = false;
    double since_s = 0.0;  ///< lines whose first value is later than this
    double last_line_s = -1.0;
    int refused = 0;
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
        for (std::size_t i = 0; i < m->name.size() && i < m->position.size(); ++i) {
            if (m->name[i] != config_.joint_name || !std::isfinite(m->position[i])) continue;
            const std::lock_guard<std::mutex> lock(ros_->mutex);
            std::deque<JointSample>& q = ros_->joint_states;
            const double t = m->header.stamp.toSec();
            if (!q.empty() && t <= q.back().t_s) return;  // out of order: dropped
            const double angle = q.empty() ? m->position[i] : q.back().angle_rad + wrap_angle(m->position[i] - q.back().angle_rad);
            q.push_back({t, angle});
            while (q.size() > 2 && q.front().t_s < t - 60.0) q.pop_front();
            return;
        }
    });
}

RosScanner::~RosScanner() = default;

int RosScanner::lines_refused() const {
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    return ros_->refused;
}

void RosScanner::take_lines(const LmsSweep& sweep, std::vector<RosiLine>& lines) {
    // Each waiting line whose values the joint's states surround gets its angles.
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    const std::deque<JointSample>& q = ros_->joint_states;
    while (!ros_->lines.empty()) {
        const sensor_msgs::LaserScan& m = *ros_->lines.front();
        const double t0 = m.header.stamp.toSec();
        const double t_last = t0 + m.time_increment * (static_cast<double>(m.ranges.size()) - 1.0);
        if (q.empty() || q.back().t_s < t_last) break;  // the joint has not reported past it yet
        if (q.front().t_s > t0) {  // from before the joint's first state here: no angle to give it
            ros_->lines.pop_front();
            continue;
        }
        const bool fits = static_cast<int>(m.ranges.size()) == sweep.values && std::abs(m.angle_increment - sweep.step_rad) < 1e-4 &&
                          std::abs(m.angle_min + 0.5 * kPi - sweep.first_angle_rad) < 1e-3;
        if (fits) lines.push_back(with_angles(m, q));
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
