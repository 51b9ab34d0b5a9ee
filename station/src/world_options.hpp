#pragma once
// The world options, the same on every command that takes --world.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "nbv/drivers/world/world_loader.hpp"
#include "world_arguments.hpp"

namespace nbv::station {


void add_world_options(CLI::App& command, WorldArguments& args);

/// Loads the world (logging its bounding box and its floor); throws InputError naming the problem.
drivers::WorldMesh load_world_from(const WorldArguments& args);

}  // namespace nbv::station
