#include "robot_options.hpp"

#include <spdlog/spdlog.h>

#include "cli_support.hpp"
#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/io/scan_files.hpp"

namespace nbv::station {

void add_robot_option(CLI::App& command, std::string& path) {
    command.add_option("--robot", path,
                       "Robot file (YAML: footprint, height, step height, body, scanner and camera mounts, "
                       "speed limits, odometry noise, image time; for real devices its rosi: and camera_device: sections; "
                       "docs/ROBOT.md). Default: the built-in "
                       "robot, assets/robots/research-0.55m.yaml (0.55 m across)");
}

RobotDescription load_robot(const std::string& path) {
    if (path.empty()) return RobotDescription{};
    try {
        const RobotDescription robot = drivers::read_robot_file(path);
        spdlog::info("robot '{}' from {}: footprint radius {:.3f} m, height {:.2f} m", robot.name, path,
                     robot.footprint_radius_m, robot.height_m);
        return robot;
    } catch (const drivers::FileError& e) {
        throw InputError(std::string("--robot: ") + e.what());
    }
}

RobotDescription session_robot(const std::string& path, const std::filesystem::path& session) {
    if (!path.empty()) return load_robot(path);
    try {
        return drivers::read_session_robot(session);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
}

}  // namespace nbv::station
