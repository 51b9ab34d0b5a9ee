// station: the nbv-station command line.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <functional>

#include "cli_support.hpp"
#include "commands/explore_command.hpp"
#include "commands/register_command.hpp"
#include "commands/suite_command.hpp"
#include "commands/render_command.hpp"
#include "commands/replay_command.hpp"
#include "commands/reregister_command.hpp"
#include "commands/gains_command.hpp"
#include "commands/sim_robot_command.hpp"
#include "commands/review_command.hpp"
#include "commands/scan_command.hpp"
#include "commands/rosi_commands.hpp"
#include "commands/camera_commands.hpp"
#include "commands/session_commands.hpp"
#include "nbv/drivers/io/scan_files.hpp"

int main(int argc, char** argv) {
    using namespace nbv::station;
    CLI::App app{"nbv-station: autonomous 3D modelling with a rotating laser scanner (RoSi)"};
    app.require_subcommand(1);
    app.fallthrough();  // global options may follow the subcommand
    std::string log_level = "info";
    app.add_option("--log-level", log_level, "Log level: trace, debug, info, warn, error, off")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
    std::function<int()> run;
    register_scan_command(app, run);
    register_calibrate_rosi_command(app, run);
    register_camera_commands(app, run);
    register_register_command(app, run);
    register_replay_command(app, run);
    register_explore_command(app, run);
    register_export_command(app, run);
    register_evaluate_command(app, run);
    register_render_command(app, run);
    register_review_command(app, run);
    register_suite_command(app, run);
    register_reregister_command(app, run);
    register_gains_command(app, run);
    register_sim_robot_command(app, run);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "error: %s (see --help)\n", e.what());
        return kExitBadInput;
    }
    auto logger = spdlog::stderr_color_mt("station");
    spdlog::set_default_logger(logger);
    spdlog::set_level(spdlog::level::from_str(log_level));
    try {
        return run();
    } catch (const InputError& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kExitBadInput;
    } catch (const nbv::drivers::FileError& e) {  // a file read that a command did not wrap
        std::fprintf(stderr, "error: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kExitFailure;
    }
}
