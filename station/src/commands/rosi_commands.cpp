#include "commands/rosi_commands.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <numbers>

#include "cli_support.hpp"
#include "nbv/drivers/camera/video_camera.hpp"
#include "nbv/drivers/io/camera_device_files.hpp"
#include "nbv/drivers/io/rosi_files.hpp"
#include "nbv/drivers/io/scan_files.hpp"

namespace nbv::station {

drivers::RobotRosi robot_rosi(const std::string& robot_file) {
    if (robot_file.empty()) throw InputError("--robot is needed: the robot file whose rosi: section names the devices");
    try {
        std::optional<drivers::RobotRosi> rosi = drivers::read_robot_rosi(robot_file);
        if (!rosi) throw InputError(robot_file + ": no rosi: section, so no devices to use (docs/ROBOT.md)");
        return *rosi;
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
}

std::unique_ptr<drivers::RosiScanner> open_scanner(const drivers::RobotRosi& rosi) {
    try {
        spdlog::info("RoSi: the LMS200 on {} at {} baud, the rotation unit on {}", rosi.scanner.lms.port,
                     rosi.scanner.lms.baud, rosi.scanner.unit.port);
        return std::make_unique<drivers::RosiScanner>(rosi.scanner);
    } catch (const drivers::SerialError& e) {
        throw InputError(e.what());
    } catch (const std::invalid_argument& e) {
        throw InputError(e.what());
    }
}

std::unique_ptr<drivers::RosiScanner> open_image_scanner(const drivers::RobotRosi& rosi) {
    if (!rosi.calibrated) {
        spdlog::warn("RoSi: no calibration ({}); the mount is taken as ideal (station calibrate-rosi)",
                     rosi.calibration_file ? rosi.calibration_file->string() : "none named");
    }
    return open_scanner(rosi);
}

OpenedCamera open_camera_device(const std::string& robot_file) {
    OpenedCamera out;
    try {
        out.device = drivers::read_robot_camera_device(robot_file);
        if (out.device) out.camera = std::make_unique<drivers::VideoCamera>(out.device->source, out.device->intrinsics);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    } catch (const std::runtime_error& e) {
        throw InputError(e.what());
    }
    return out;
}

namespace {

struct CalibrateArguments {
    std::string robot;
    std::string out;
    double turns = 1.1;
};

int run_calibrate(const CalibrateArguments& args) {
    const drivers::RobotRosi rosi = robot_rosi(args.robot);
    std::filesystem::path out = args.out;
    if (out.empty()) {
        if (!rosi.calibration_file) throw InputError("--out is needed: the robot file's rosi: section names no calibration_file");
        out = *rosi.calibration_file;
    }
    check_output_path(out);
    std::unique_ptr<drivers::RosiScanner> scanner = open_scanner(rosi);
    spdlog::info("RoSi: taking {:.2f} turns of lines (aim the scanner at a room corner: two walls and the floor)", args.turns);
    std::vector<RosiLine> lines;
    std::string why;
    const DeviceStatus s = scanner->collect_lines(args.turns * 2.0 * std::numbers::pi, lines, why);
    if (s != DeviceStatus::Ok) {
        spdlog::error("the RoSi took no lines: {} ({})", to_string(s), why);
        return kExitFailure;
    }
    spdlog::info("RoSi: {} lines; fitting the mount", lines.size());
    const RosiCalibration c = calibrate_rosi_mount(lines, scanner->sweep(), rosi.scanner.mount);
    if (c.outcome != RosiCalibrationOutcome::Calibrated) {
        spdlog::error("no calibration: {} ({} planes found, a turn of {:.0f} deg)", to_string(c.outcome), c.planes,
                      c.turn_rad * 180 / std::numbers::pi);
        return kExitFailure;
    }
    // Written whole to a neighbour first: a calibration that was there is never left half written.
    const std::filesystem::path part = out.string() + ".part";
    {
        std::ofstream f(part);
        f << drivers::rosi_calibration_text(c);
        if (!f) throw InputError("cannot write " + part.string());
    }
    std::filesystem::rename(part, out);
    std::printf("RoSi mount from %zu lines, %d planes (%d points): planes' RMS %.2f mm before, %.2f mm after\n",
                lines.size(), c.planes, c.points, 1000 * c.rms_before_m, 1000 * c.rms_after_m);
    std::printf("  alpha zero %.3f deg, tilt %.3f deg, offsets %.1f / %.1f mm\n", c.mount.alpha_zero_rad * 180 / std::numbers::pi,
                c.mount.tilt_rad * 180 / std::numbers::pi, 1000 * c.mount.offset_x_m, 1000 * c.mount.offset_y_m);
    std::printf("wrote %s\n", out.string().c_str());
    return kExitOk;
}

}  // namespace

bool robot_has_camera_device(const std::string& robot_file) {
    try {
        return drivers::read_robot_camera_device(robot_file).has_value();
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
}

DeviceImages take_device_images(const std::string& robot_file) {
    const drivers::RobotRosi rosi = robot_rosi(robot_file);
    const OpenedCamera camera = open_camera_device(robot_file);
    std::unique_ptr<drivers::RosiScanner> scanner = open_image_scanner(rosi);
    DeviceImages out;
    out.depth = scanner->acquire();
    const drivers::RosiTiming& t = scanner->last_timing();
    if (!out.depth.ok()) return out;
    spdlog::info("RoSi: {} lines in {:.2f} s, ready {:.1f} ms after the last; {} rows missing; the unit's clock {:+.0f} ppm",
                 t.lines, t.duration_s, 1000 * t.latency_s, t.rows_missing, t.clock_drift_ppm);
    if (camera.camera) {
        out.camera = camera.camera->capture();
        out.camera_intrinsics = camera.device->intrinsics.pinhole;
        if (out.camera.empty()) spdlog::warn("{}: the scan stays uncoloured", camera.camera->last_error());
    }
    return out;
}

void register_calibrate_rosi_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<CalibrateArguments>();
    CLI::App* cmd = app.add_subcommand(
        "calibrate-rosi",
        "Find the RoSi's mount on its rotation unit (the LMS's angle zero, the scan plane's tilt, the mirror's offsets) "
        "from a full turn of a room corner, with the robot file's devices, and write the calibration file "
        "(docs/ACQUISITION.md)");
    cmd->add_option("--robot", args->robot, "Robot file whose rosi: section names the devices (docs/ROBOT.md)")->required();
    cmd->add_option("--out", args->out, "Calibration file to write (default: the rosi: section's calibration_file)");
    cmd->add_option("--turns", args->turns, "Turns of lines to take, at least 1 (default 1.1)")->check(CLI::Range(1.0, 5.0));
    cmd->callback([&run, args] { run = [args] { return run_calibrate(*args); }; });
}

}  // namespace nbv::station
