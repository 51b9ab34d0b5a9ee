#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace nbv::station {

/// `station render SESSION --out FILE.png [--view top|iso|grid|scan:N] [--size WxH]
/// [--camera EYE,TARGET,UP] [--overlay] [--points]`: one picture of a session, off-screen.
void register_render_command(CLI::App& app, std::function<int()>& run);

}  // namespace nbv::station
