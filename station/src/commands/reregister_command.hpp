#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

/// `station reregister SESSION... [--seed N] [--csv FILE]`: each image of simulated sessions
/// registered again as a mission does, against the images before it at their true poses, from
/// a guess drawn from its odometry uncertainty; the accepted, the wrong and the refused counted
/// (reregister_command.cpp).
void register_reregister_command(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
