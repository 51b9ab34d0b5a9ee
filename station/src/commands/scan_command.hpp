#pragma once
// `station scan`: one depth image in a simulated world (or from the robot's RoSi devices),
// filtered, triangulated and colored.
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

/// Registers the subcommand; `run` is set to the function that executes it after parsing.
void register_scan_command(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
