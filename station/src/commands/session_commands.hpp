#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

/// `station export SESSION --format glb|gltf|obj|dae|stl|ply|pcd --out FILE [--merge M]`: the
/// registered model as a mesh (through assimp) or its points, world frame (export_command.cpp).
void register_export_command(CLI::App& app, std::function<int()>& run);

/// `station evaluate SESSION [--world FILE]`: completeness and accuracy against the world, JSON.
void register_evaluate_command(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
