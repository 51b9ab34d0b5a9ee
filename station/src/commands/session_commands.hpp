#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

/// `station export SESSION --format ply --out FILE`: the registered model's points in the world
/// frame.
void register_export_command(CLI::App& app, std::function<int()>& run);

/// `station evaluate SESSION [--world FILE]`: completeness and accuracy against the world, JSON.
void register_evaluate_command(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
