#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

/// `station explore [--world FILE] [--start X,Y,YAW] [--planner nbv|frontier] [--seed N]
/// [--max-scans N] --out SESSION`: autonomous exploration of a simulated world.
void register_explore_command(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
