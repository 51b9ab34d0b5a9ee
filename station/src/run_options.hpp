#pragma once
// An exploration's options as journal.jsonl's begin record keeps them (live_session.hpp), so that
// `explore --resume` goes on as the run would have.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "nbv/engine/math/pose2.hpp"
#include "world_arguments.hpp"

namespace nbv::station {

/// Bounds that explore's command line and the journal's options share.
inline constexpr int kMaxScansLimit = 100000;
inline constexpr int kMinRingImages = 2;
inline constexpr int kMaxRingImages = 12;

/// How a ROS 1 robot is read and driven (`explore --ros-*`).
struct RosRobotOptions {
    /// The base takes its motions as navigation goals (move_base_simple/goal and move_base/status,
    /// `--ros-base goals`) instead of cmd_vel.
    bool goals = false;
    /// The RoSi's turn from tf (the laser frame in base_link) instead of joint_states, and the
    /// scanner's and camera's mounts from tf instead of the robot file's (`--ros-rosi-angle tf`).
    bool angles_from_tf = false;
    /// Not empty: the images from the sweeps (sensor_msgs/PointCloud2) on this topic instead of the
    /// RoSi's lines, about the robot file's scanner mount (`--ros-cloud`).
    std::string cloud_topic;
    /// Not empty: the camera's raw pictures (image_raw) on this topic, undistorted by its
    /// CameraInfo, instead of the rectified camera/image_rect_color (`--ros-camera-raw`).
    std::string camera_raw_topic;
};

struct RunOptions {
    WorldArguments world;
    Pose2 start{};
    std::string planner = "nbv";
    std::uint64_t seed = 1;
    int max_scans = 0;
    double max_mission_time_min = 240.0;
    int ring_images = 3;
    std::string loop_closing = "slerp";
    /// Not empty: the mission ran on this robot file's devices (`explore --devices`; absolute),
    /// and there is no world.
    std::string devices_robot_file;
    bool on_devices() const { return !devices_robot_file.empty(); }
    /// The mission ran on a ROS 1 robot (`explore --ros`), and there is no world; read and driven so.
    bool ros = false;
    RosRobotOptions ros_robot;
    bool on_robot() const { return on_devices() || ros; }
};

/// The begin record's "options" (the world's path made absolute; "devices" instead of "world"
/// for a mission on devices).
nlohmann::json run_options_json(const RunOptions& options);

/// The options of a journal's first record (its text); throws InputError naming `file` where it
/// is no nbv-session-journal begin record of version 1 or an option is missing or malformed.
RunOptions run_options_from_begin_record(const std::string& record, const std::string& file);

}  // namespace nbv::station
