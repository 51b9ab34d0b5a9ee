#pragma once
// The world options, the same on every command that takes --world.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "nbv/drivers/world/world_loader.hpp"

namespace nbv::station {

struct WorldArguments {
    std::string path;  ///< empty: the built-in building
    std::string up = "y";
    double scale = 1.0;
    bool add_floor = false;
    std::optional<double> ceiling_m;
    std::optional<double> floor_z_m;         ///< --floor-z: the floor's height, not found
    std::optional<Eigen::Vector2d> start_xy;  ///< set by the command: the floor is found under it
};

void add_world_options(CLI::App& command, WorldArguments& args);

/// Loads the world (logging its bounding box and its floor); throws InputError naming the problem.
drivers::WorldMesh load_world_from(const WorldArguments& args);

}  // namespace nbv::station
