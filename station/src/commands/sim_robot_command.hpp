#pragma once
// `station sim-robot --ros`: the simulated robot in a world as a ROS 1 robot, in its own process
// (drivers/ros/sim_robot_node.hpp), until Ctrl-C or SIGTERM. Built without ROS, it says so.
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

void register_sim_robot_command(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
