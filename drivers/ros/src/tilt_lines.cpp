#include "tilt_lines.hpp"

#include <algorithm>
#include <cmath>

#include "nbv/engine/math/angles.hpp"

namespace nbv::drivers {

TiltSweep::TiltSweep(const Eigen::Isometry3d& T_base_scanner, const Eigen::Vector3d& axis, const Eigen::Isometry3d& T_base_laser_ref,
                     double turned_back_rad)
    : T_scanner_base_(T_base_scanner.inverse()),
      axis_(axis.normalized()),
      R_ref_(T_base_laser_ref.linear()),
      turned_back_rad_(turned_back_rad) {}

double TiltSweep::angle_of(const Eigen::Isometry3d& T_base_laser) const {
    const Eigen::AngleAxisd turn(T_base_laser.linear() * R_ref_.transpose());
    return turn.axis().dot(axis_) >= 0 ? turn.angle() : -turn.angle();
}

void TiltSweep::add_all(const sensor_msgs::LaserScan& m, const Eigen::Isometry3d& T_begin, const Eigen::Isometry3d& T_end) {
    const std::size_t n = m.ranges.size();
    const Eigen::Quaterniond q0(T_begin.linear()), q1(T_end.linear());
    has_remission_ = has_remission_ && m.intensities.size() == n;
    for (std::size_t j = 0; j < n; ++j) {
        const float r = m.ranges[j];
        if (!std::isfinite(r) || r < m.range_min || r > m.range_max) continue;
        const double u = n > 1 ? static_cast<double>(j) / static_cast<double>(n - 1) : 0.0;
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = q0.slerp(u, q1).toRotationMatrix();
        T.translation() = (1.0 - u) * T_begin.translation() + u * T_end.translation();
        const double a = m.angle_min + m.angle_increment * static_cast<double>(j);
        points_.push_back((T_scanner_base_ * T * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0)).cast<float>());
        if (has_remission_) remission_.push_back(std::clamp(m.intensities[j], 0.0f, 1.0f));
    }
    ++lines_;
}

bool TiltSweep::add(const sensor_msgs::LaserScan& m, const Eigen::Isometry3d& T_begin, const Eigen::Isometry3d& T_end) {
    Eigen::Isometry3d mid = T_begin;
    mid.linear() = Eigen::Quaterniond(T_begin.linear()).slerp(0.5, Eigen::Quaterniond(T_end.linear())).toRotationMatrix();
    const double raw = angle_of(mid);
    const double angle = lines_ == 0 && direction_ == 0 ? raw : last_ + wrap_angle(raw - last_);  // unwrapped across turns
    if (lines_ == 0 && direction_ == 0) {
        low_ = high_ = last_ = extreme_ = angle;
        add_all(m, T_begin, T_end);
        return false;
    }
    if (direction_ == 0 && std::abs(angle - last_) > 0) direction_ = angle > last_ ? 1 : -1;
    if (direction_ != 0) {
        if ((angle - extreme_) * direction_ > 0) extreme_ = angle;  // still going
        if ((extreme_ - angle) * direction_ > turned_back_rad_) {   // turned back at the end of its travel
            direction_ = -direction_, extreme_ = angle;
            if (++turns_back_ == 2) return true;  // a whole stroke, end to end
            // The lines so far were a stroke begun part way: the image begins at this end.
            points_.clear(), remission_.clear(), has_remission_ = true, lines_ = 0;
            low_ = high_ = angle;
        }
    }
    last_ = angle;
    low_ = std::min(low_, angle), high_ = std::max(high_, angle);
    if (high_ - low_ > M_PI) return true;  // a spinning unit's half turn
    add_all(m, T_begin, T_end);
    return false;
}

DepthImage TiltSweep::image(const RosiGeometry& geometry, CloudImageReport* report) const {
    return cloud_image(points_, has_remission_ ? remission_ : std::vector<float>{}, geometry, report);
}

}  // namespace nbv::drivers
