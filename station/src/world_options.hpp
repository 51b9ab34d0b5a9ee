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
};

void add_world_options(CLI::App& command, WorldArguments& args);

/// Loads the world (logging its bounding box); throws InputError naming the problem.
drivers::WorldMesh load_world_from(const WorldArguments& args);

}  // namespace nbv::station
