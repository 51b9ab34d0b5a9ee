#pragma once
// Small worlds built in memory for tests, and helpers shared by the test files.
#include <filesystem>
#include <string>

#include "nbv/drivers/world/world_mesh.hpp"

namespace nbv::testing {

/// A closed box room [0, size_x] x [0, size_y] x [0, height], faces inward, one material per wall
/// (colors differ so camera tests can tell them apart).
drivers::WorldMesh box_room(float size_x = 6.0f, float size_y = 5.0f, float height = 2.6f);

/// A fresh, empty folder under the system's temp folder.
std::filesystem::path temp_dir(const std::string& name);

std::string read_file(const std::filesystem::path& path);

/// ../shared/data, the project's real test data.
std::filesystem::path shared_data_dir();
std::filesystem::path builtin_world();

}  // namespace nbv::testing
