#pragma once
// `station explore`'s options (explore_command.cpp registers them) and its run
// (explore_run.cpp).
#include <cstdint>
#include <string>
#include <vector>

#include "world_options.hpp"

namespace nbv::station {

struct ExploreArguments {
    WorldArguments world;
    std::string start;
    std::string planner = "nbv";
    std::uint64_t seed = 1;
    int max_scans = 0;                 // no limit
    double max_mission_time_min = 240.0;
    int ring_images = 3;
    std::string loop_closing = "slerp";
    std::string out;
    bool force = false;
    std::string web;            ///< HOST:PORT: supervised through the web station
    std::vector<std::string> web_names;  ///< more host names it answers to
    bool auto_approve = false;  ///< with --web: the station approves every proposal itself
    bool exit_when_done = false;
    std::string robot;  ///< --robot: the robot file
    std::string resume;  ///< --resume SESSION: go on with an unfinished session
    double sim_pace = 0.0;  ///< --sim-pace: wall seconds per simulated second (0: as fast as it goes)
    bool devices = false;   ///< --devices: the robot file's devices instead of a simulated world
    bool ros = false;       ///< --ros: a ROS 1 robot instead of a simulated world
    std::string record;     ///< --record BAG: with --ros, the session as a ROS bag too
    std::string ros_base = "velocity";  ///< --ros-base: with --ros, velocity (cmd_vel) or goals (move_base)
    std::string ros_rosi_angle = "joint_states";  ///< --ros-rosi-angle: with --ros, joint_states or tf
    std::string ros_cloud;  ///< --ros-cloud TOPIC: with --ros, the images from PointCloud2 sweeps
    std::string ros_camera_raw;  ///< --ros-camera-raw TOPIC: with --ros, a raw camera undistorted here
};

/// Explores as `args` say: a fresh session, or one resumed. Returns the exit code.
int run_explore(const ExploreArguments& args);

}  // namespace nbv::station
