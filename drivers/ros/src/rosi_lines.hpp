#pragma once
// The RoSi's LaserScan lines with their axis angles from the unit's JointState or tf (private to
// drivers/ros): what the live scanner (ros_scanner.cpp) and a bag's replay (session_bag.cpp)
// both do with a line. Each value's time is its line's stamp plus its index times
// time_increment; its axis angle the joint's, interpolated between the states around that time
// (unwrapped across turns); the LMS's angle is the LaserScan's plus 90 deg.
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>

#include <Eigen/Geometry>
#include <deque>
#include <optional>
#include <string>

#include "nbv/engine/acquisition/rosi_assembly.hpp"

namespace nbv::drivers {

/// The unit's angle over time, unwrapped.
class JointTrack {
public:
    /// Takes joint `name`'s position from `m`; false where `m` holds none, or comes out of order.
    bool add(const sensor_msgs::JointState& m, const std::string& name);
    /// Takes the angle at `t_s` (wrapped or not); false where it is not finite or out of order.
    bool add(double t_s, double angle_rad);
    /// Forgets states older than `keep_s` before the newest (two at least stay).
    void forget_before(double keep_s);
    bool empty() const { return states_.empty(); }
    std::size_t size() const { return states_.size(); }
    /// The states surround every value of `m` (so that with_angles can give it angles).
    bool surrounds(const sensor_msgs::LaserScan& m) const;
    /// The first state comes after `m` began: no angle can be given to it, now or later.
    bool began_after(const sensor_msgs::LaserScan& m) const;
    /// The newest state reports up to at least `m`'s last value.
    bool reaches(const sensor_msgs::LaserScan& m) const;
    /// `m` with each value's axis angle (surrounds(m) must hold); ranges beyond range_max, NaN or
    /// inf as no echo; intensities, where the line has them, as remission in [0, 1].
    RosiLine with_angles(const sensor_msgs::LaserScan& m) const;

private:
    struct Sample {
        double t_s = 0.0;
        double angle_rad = 0.0;
    };
    std::deque<Sample> states_;
};

/// What tf made of a line.
enum class TfLine {
    Taken,    ///< tf has it (its poses, or its angles in the track)
    NotYet,   ///< tf does not reach its last value (yet: a live buffer may still get there)
    Refused,  ///< it cannot be used (`why` says why)
};

/// The laser frame's poses in `base` at a line's first and last value.
struct LinePoses {
    TfLine outcome = TfLine::Refused;
    Eigen::Isometry3d begin = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d end = Eigen::Isometry3d::Identity();
};

/// `m`'s laser poses from tf: NotYet where tf does not reach its last value, Refused where it
/// reaches the last and not the first (older than the buffer). `why` takes tf's reason.
LinePoses line_poses_from_tf(const tf2::BufferCore& tf, const std::string& base, const sensor_msgs::LaserScan& m,
                             std::string* why = nullptr);

/// `m`'s angles at its first and last value from tf (the laser frame's pose in `base`,
/// rosi_frames.hpp) into `track`; `scanner` (the mount the angles are about) is taken from the
/// first line's where empty.
TfLine add_angles_from_tf(const tf2::BufferCore& tf, const std::string& base, const sensor_msgs::LaserScan& m,
                          std::optional<Eigen::Isometry3d>& scanner, JointTrack& track, std::string& why);

/// The time of `m`'s last value.
double line_end_s(const sensor_msgs::LaserScan& m);
/// `m` has the values, step and first angle of `sweep` (a line of this geometry).
bool line_fits(const sensor_msgs::LaserScan& m, const LmsSweep& sweep);

}  // namespace nbv::drivers
