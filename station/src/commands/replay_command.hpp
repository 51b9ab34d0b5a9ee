#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

/// `station replay DIR --format 3dtk|pcd|ply --out SESSION`: registers a recorded sequence into
/// one map from its initial poses, closes loops, and writes the session (poses.json, model.ply).
void register_replay_command(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
