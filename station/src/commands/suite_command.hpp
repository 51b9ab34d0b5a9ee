#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

/// `station suite`: explores seeded random buildings with several seeds each, evaluates every
/// run and writes the table with its distribution (docs/SUITE.md).
void register_suite_command(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
