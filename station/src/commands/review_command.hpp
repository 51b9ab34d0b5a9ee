#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

/// `station review SESSION --out DIR [--views LIST] [--size WxH] [--force]`: loads a finished or partial
/// session, prints what it holds (images and their registration, outcome, rooms, doors, the
/// log's end, the next view) and renders its views into DIR.
void register_review_command(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
