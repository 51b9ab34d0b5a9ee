#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

/// `station gains SESSION... [--csv FILE]`: each stop of explored, evaluated simulated sessions
/// rated as the planner would have rated it, against the coverage it added (gains_command.cpp).
void register_gains_command(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
