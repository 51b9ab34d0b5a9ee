#pragma once
// A rotating 2D scanner on ROS behind the engine's DepthScanner (the paper's RoSi as ROS users
// have one: a SICK LMS200 on a slip ring or servo): sensor_msgs/LaserScan lines on `scan` and the
// unit's angle as sensor_msgs/JointState on `joint_states` (the joint `joint_name`). Each value's
// time is its line's stamp plus its index times time_increment; its axis angle the joint's,
// interpolated between the states around that time (unwrapped across turns); the LMS's angle is
// the LaserScan's plus 90 deg (a 180 deg line from -90 to +90 deg, as ROS's SICK drivers publish
// it). An image takes the lines whose first value came after it was asked for, until the unit
// has turned a half turn and a row, and is assembled with the mount (assemble_rosi_image, as
// RosiScanner does). Ranges beyond range_max, NaN or inf are no echo; intensities, where the
// line has them, are the remission (taken as [0, 1]).
// With RosiAngleSource::Tf the angles come from tf instead, as on a robot whose URDF holds the
// unit (robot_state_publisher turning its joint): the laser frame's pose in `base_frame` at each
// line's first and last value, whatever frames lie between, gives the unit's angle
// (rosi_frames.hpp), and mount_from_tf() the scanner's mount. With tf the unit may also be a
// tilting one (a scan plane turned about another axis than its middle beam: a nodding unit, or a
// plane spun about the vertical): mount_from_tf() tells it from two lines' laser frames, and an
// image is then one stroke of its lines, each value where the laser stood at its time, put into
// the engine's cells as a sweep is (tilt_lines.hpp, cloud_image.hpp).
#include <Eigen/Geometry>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include "nbv/drivers/ros/ros_node.hpp"
#include "nbv/engine/acquisition/rosi_assembly.hpp"
#include "nbv/engine/sensors.hpp"

namespace nbv::drivers {

class TiltSweep;

enum class RosiAngleSource {
    JointState,  ///< sensor_msgs/JointState of joint_name on joint_topic
    Tf,          ///< the laser frame's pose in base_frame from tf
};

struct RosScannerConfig {
    RosiAngleSource angle_source = RosiAngleSource::JointState;
    std::string base_frame = "base_link";  ///< with Tf: the robot's frame (REP 105)
    std::string scan_topic = "scan";
    std::string joint_topic = "joint_states";
    std::string joint_name = "rosi_joint";
    RosiGeometry geometry = [] {
        RosiGeometry g;
        g.alpha_step_rad = 0.017453292519943295;  // the lines' 1 deg
        return g;
    }();
    RosiMount mount;               ///< from a calibration (station calibrate-rosi's)
    double image_timeout_s = 30.0; ///< the longest an image may take

    void validate() const;  ///< std::invalid_argument naming the first bad value
};

/// Which lines an image took: the stamps of its first and last LaserScan (a bag's replay takes
/// the same ones, session_bag.hpp).
struct RosImageWindow {
    double first_line_s = 0.0;
    double last_line_s = 0.0;
};

class RosScanner final : public DepthScanner {
public:
    RosScanner(std::shared_ptr<RosNode> node, RosScannerConfig config);
    ~RosScanner() override;
    RosScanner(const RosScanner&) = delete;
    RosScanner& operator=(const RosScanner&) = delete;

    const RosiGeometry& geometry() const override { return config_.geometry; }
    Acquisition acquire() override;
    void interrupt() override { interrupted_.store(true); }

    /// Lines refused so far (a value count that is not the geometry's, angles that do not fit).
    int lines_refused() const;
    /// The lines the last image took.
    RosImageWindow last_window() const;
    /// With RosiAngleSource::Tf: the scanner's mount in `base_frame` (the engine's scanner frame,
    /// rosi_frames.hpp) from the first lines' frames (and whether the unit is a RoSi or a tilting
    /// one), waited for up to `wait_s`; std::runtime_error
    /// saying what did not come. The images are assembled in this frame from then on.
    Eigen::Isometry3d mount_from_tf(double wait_s);
    /// After mount_from_tf: the unit turns its plane about another axis than the middle beam.
    bool tilting() const;
    /// With Tf, after mount_from_tf: `frame`'s pose in the scanner frame (a camera's mount), waited
    /// for up to `wait_s`; nullopt where tf does not connect them.
    std::optional<Eigen::Isometry3d> in_scanner_frame(const std::string& frame, double wait_s);

private:
    struct Ros;
    /// The waiting lines the joint's states (or tf) now surround, with their angles, onto `lines`.
    void take_lines(const LmsSweep& sweep, std::vector<RosiLine>& lines);
    /// A tilting unit's waiting lines that tf now covers into `sweep`; true once it is whole.
    bool take_tilt_lines(TiltSweep& sweep);
    std::shared_ptr<RosNode> node_;
    RosScannerConfig config_;
    std::unique_ptr<Ros> ros_;
    std::atomic<bool> interrupted_{false};
};

}  // namespace nbv::drivers
