#pragma once
// Running another program and waiting for it, its output into files (the suite's runs).
#include <filesystem>
#include <string>
#include <vector>

namespace nbv::station {

/// Runs argv[0] with the arguments (no shell), stdout into `out`, stderr into `err` (truncated
/// first), and returns its exit code (128 + the signal's number when a signal ended it). Throws
/// std::runtime_error when it cannot be started.
int run_child(const std::vector<std::string>& argv, const std::filesystem::path& out, const std::filesystem::path& err);

/// This program's own executable (to run its other commands).
std::filesystem::path own_executable();

}  // namespace nbv::station
