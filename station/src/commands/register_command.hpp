#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

/// `station register TARGET SOURCE [--init X,Y,Z,ROLL,PITCH,YAW]`: registers two recorded
/// scans and prints the result as JSON.
void register_register_command(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
