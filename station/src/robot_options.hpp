#pragma once
// --robot ROBOT.yaml, the same on every command that simulates or plans (docs/ROBOT.md).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "nbv/engine/robot_description.hpp"

namespace nbv::station {

void add_robot_option(CLI::App& command, std::string& path);

/// The robot of `path` (empty: the default robot); throws InputError naming the file and key.
RobotDescription load_robot(const std::string& path);

/// A session's robot: `path` where given, else the session's robot.yaml, else the default.
RobotDescription session_robot(const std::string& path, const std::filesystem::path& session);

}  // namespace nbv::station
