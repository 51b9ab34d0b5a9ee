#pragma once
// A tilting unit's LaserScan lines as the engine's depth image (private to drivers/ros): a scan
// plane turned about another axis than its middle beam (a nodding Hokuyo or SICK, a scan plane
// spun about the vertical), its laser frame's pose from tf at each line's first and last value.
// Each value is put where the laser stood at its time (the pose between the line's two,
// interpolated), moved into the scanner frame (rosi_frames.hpp's tilt_scanner_frame) and the
// sweep's points into the engine's cells as an assembler's sweep is (cloud_image.hpp). A sweep
// is one stroke: from the unit's turn back at one end of its travel to the next (a nodding
// unit), or a half turn (a spinning one, whose line spans half a circle). Pure: no ROS calls.
#include <sensor_msgs/LaserScan.h>

#include <Eigen/Geometry>
#include <vector>

#include "nbv/engine/acquisition/cloud_image.hpp"

namespace nbv::drivers {

class TiltSweep {
public:
    /// `T_base_scanner`: the frame the image is taken in; `axis`: the unit's (robot frame, unit);
    /// `T_base_laser_ref`: the laser at angle 0; `turned_back_rad`: how far the plane must come
    /// back from an end of its travel to count as a turn back (half a cell: tf's own jitter
    /// stays below it).
    TiltSweep(const Eigen::Isometry3d& T_base_scanner, const Eigen::Vector3d& axis, const Eigen::Isometry3d& T_base_laser_ref,
              double turned_back_rad);

    /// Adds line `m`, the laser at `T_begin` at its first value and `T_end` at its last; true
    /// when the sweep was already whole without it (the line is then not taken: it begins the next).
    bool add(const sensor_msgs::LaserScan& m, const Eigen::Isometry3d& T_begin, const Eigen::Isometry3d& T_end);
    /// Adds `m` whatever the stroke (a recorded image's lines, its window known).
    void add_all(const sensor_msgs::LaserScan& m, const Eigen::Isometry3d& T_begin, const Eigen::Isometry3d& T_end);
    int lines() const { return lines_; }
    /// The unit's angle at a laser pose (about the axis from the reference, rad).
    double angle_of(const Eigen::Isometry3d& T_base_laser) const;
    DepthImage image(const RosiGeometry& geometry, CloudImageReport* report = nullptr) const;

private:
    Eigen::Isometry3d T_scanner_base_;
    Eigen::Vector3d axis_;
    Eigen::Matrix3d R_ref_;
    double turned_back_rad_;
    std::vector<Eigen::Vector3f> points_;
    std::vector<float> remission_;
    bool has_remission_ = true;
    int lines_ = 0;
    int turns_back_ = 0;   ///< seen since the image began
    int direction_ = 0;    ///< +1, -1 while moving; 0 before it moved
    double low_ = 0.0, high_ = 0.0, last_ = 0.0, extreme_ = 0.0;
};

}  // namespace nbv::drivers
