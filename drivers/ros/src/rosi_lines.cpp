#include "rosi_lines.hpp"

#include <algorithm>
#include <cmath>

#include "nbv/engine/math/angles.hpp"
#include "ros_conversions.hpp"
#include "rosi_frames.hpp"

namespace nbv::drivers {

bool JointTrack::add(const sensor_msgs::JointState& m, const std::string& name) {
    for (std::size_t i = 0; i < m.name.size() && i < m.position.size(); ++i) {
        if (m.name[i] == name) return add(m.header.stamp.toSec(), m.position[i]);
    }
    return false;
}

bool JointTrack::add(double t_s, double angle_rad) {
    if (!std::isfinite(angle_rad) || (!states_.empty() && t_s <= states_.back().t_s)) return false;  // out of order: dropped
    const double angle = states_.empty() ? angle_rad : states_.back().angle_rad + wrap_angle(angle_rad - states_.back().angle_rad);
    states_.push_back({t_s, angle});
    return true;
}

void JointTrack::forget_before(double keep_s) {
    if (states_.empty()) return;
    const double newest = states_.back().t_s;
    while (states_.size() > 2 && states_.front().t_s < newest - keep_s) states_.pop_front();
}

double line_end_s(const sensor_msgs::LaserScan& m) {
    return m.header.stamp.toSec() + m.time_increment * (static_cast<double>(m.ranges.size()) - 1.0);
}

bool JointTrack::reaches(const sensor_msgs::LaserScan& m) const { return !states_.empty() && states_.back().t_s >= line_end_s(m); }

bool JointTrack::began_after(const sensor_msgs::LaserScan& m) const {
    return !states_.empty() && states_.front().t_s > m.header.stamp.toSec();
}

bool JointTrack::surrounds(const sensor_msgs::LaserScan& m) const { return reaches(m) && !began_after(m) && states_.size() >= 2; }

RosiLine JointTrack::with_angles(const sensor_msgs::LaserScan& m) const {
    RosiLine line;
    line.range_m.resize(m.ranges.size());
    line.axis_rad.resize(m.ranges.size());
    if (m.intensities.size() == m.ranges.size()) line.remission.resize(m.ranges.size());
    const double t0 = m.header.stamp.toSec(), dt = m.time_increment;
    std::size_t k = 0;  // states_[k].t_s <= t < states_[k + 1].t_s
    for (std::size_t j = 0; j < m.ranges.size(); ++j) {
        const double t = t0 + dt * static_cast<double>(j);
        while (k + 2 < states_.size() && states_[k + 1].t_s <= t) ++k;
        const double span = states_[k + 1].t_s - states_[k].t_s, u = span > 0 ? (t - states_[k].t_s) / span : 0.0;
        line.axis_rad[j] = states_[k].angle_rad + u * (states_[k + 1].angle_rad - states_[k].angle_rad);
        const float r = m.ranges[j];
        line.range_m[j] = std::isfinite(r) && r <= m.range_max && r >= m.range_min ? r : std::nanf("");
        if (!line.remission.empty()) line.remission[j] = std::clamp(m.intensities[j], 0.0f, 1.0f);
    }
    return line;
}

bool line_fits(const sensor_msgs::LaserScan& m, const LmsSweep& sweep) {
    return static_cast<int>(m.ranges.size()) == sweep.values && std::abs(m.angle_increment - sweep.step_rad) < 1e-4 &&
           std::abs(m.angle_min + 0.5 * kPi - sweep.first_angle_rad) < 1e-3;
}

LinePoses line_poses_from_tf(const tf2::BufferCore& tf, const std::string& base, const sensor_msgs::LaserScan& m,
                             std::string* why) {
    LinePoses out;
    const std::optional<Eigen::Isometry3d> end = transform_at(tf, base, m.header.frame_id, ros::Time(line_end_s(m)), why);
    if (!end) {
        out.outcome = TfLine::NotYet;
        return out;
    }
    const std::optional<Eigen::Isometry3d> begin = transform_at(tf, base, m.header.frame_id, m.header.stamp, why);
    if (!begin) return out;  // Refused: older than the buffer
    out = {TfLine::Taken, *begin, *end};
    return out;
}

TfLine add_angles_from_tf(const tf2::BufferCore& tf, const std::string& base, const sensor_msgs::LaserScan& m,
                          std::optional<Eigen::Isometry3d>& scanner, JointTrack& track, std::string& why) {
    const LinePoses poses = line_poses_from_tf(tf, base, m, &why);
    if (poses.outcome != TfLine::Taken) return poses.outcome;
    const std::string& laser = m.header.frame_id;
    const ros::Time t0 = m.header.stamp, t1(line_end_s(m));
    const Eigen::Isometry3d &T0 = poses.begin, &T1 = poses.end;
    if (!scanner) scanner = rosi_scanner_frame(T0);
    if (!scanner) {
        why = "the laser's middle beam (x of " + laser + ") stands within 25 deg of vertical";
        return TfLine::Refused;
    }
    const std::optional<double> b0 = rosi_axis_angle(*scanner, T0), b1 = rosi_axis_angle(*scanner, T1);
    if (!b0 || !b1) {
        why = "the laser's middle beam is not the unit's axis (the unit was taken for a RoSi)";
        return TfLine::Refused;
    }
    if (!track.add(t0.toSec(), *b0) || !track.add(t1.toSec(), *b1)) {
        why = "the line came out of order";
        return TfLine::Refused;
    }
    return TfLine::Taken;
}

}  // namespace nbv::drivers
