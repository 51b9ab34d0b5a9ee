#include "commands/scan_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_support.hpp"
#include "commands/rosi_commands.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "robot_options.hpp"
#include "world_options.hpp"

namespace nbv::station {
namespace {

struct ScanArguments {
    WorldArguments world;
    std::string pose;
    std::string robot;  ///< --robot: the robot file
    std::uint64_t seed = 1;
    int cone_deg = 180;
    std::string out;
    std::string frame = "world";
    bool devices = false;  ///< --devices: the robot file's RoSi instead of a simulated world
    std::string camera_out;  ///< --camera-out: the camera's image as PNG
};

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The image, the camera's, where it was taken (world frame) and the simulated time, from the
/// simulator or the robot's devices.
struct Taken {
    Acquisition acquisition;
    RgbImage camera;
    Eigen::Isometry3d T_world_robot = Eigen::Isometry3d::Identity();
    double time_s = 0.0;
};

Taken take_simulated(const ScanArguments& args, const Pose2& pose, const RobotDescription& robot) {
    WorldArguments world_args = args.world;
    world_args.start_xy = pose.translation();
    const drivers::WorldMesh world = load_world_from(world_args);
    drivers::SimulationConfig config = drivers::simulation_for(robot, args.seed);
    config.scanner.geometry.cone_rad = deg_to_rad(args.cone_deg);
    std::unique_ptr<drivers::SimulatedRobot> sim;
    try {
        sim = std::make_unique<drivers::SimulatedRobot>(world, pose, robot, config);
    } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--pose: ") + e.what());
    }
    Taken t;
    t.acquisition = sim->scanner().acquire();
    if (t.acquisition.ok()) t.camera = sim->camera().capture();
    // The engine's estimate of where the scan was taken: the given pose (odometry at the start).
    t.T_world_robot = sim->base().odometry().to_isometry(world.floor_z());
    t.time_s = sim->base().time_s();
    return t;
}

int run_scan(const ScanArguments& args) {
    if (args.pose.empty() && !args.devices) throw InputError("--pose is needed (where the simulated robot stands)");
    const Pose2 pose = args.pose.empty() ? Pose2{} : parse_pose2(args.pose, "--pose");
    const std::filesystem::path out = args.out;
    check_output_path(out);
    try {
        drivers::scan_format_from_extension(out);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    if (!args.camera_out.empty()) check_output_path(args.camera_out);
    RobotDescription robot = load_robot(args.robot);
    if (args.devices && !args.camera_out.empty() && !robot_has_camera_device(args.robot)) {
        throw InputError("--camera-out: the robot file names no camera_device (docs/ROBOT.md)");
    }
    auto start = std::chrono::steady_clock::now();
    Taken taken;
    if (args.devices) {
        DeviceImages images = take_device_images(args.robot);
        taken.acquisition = std::move(images.depth);
        taken.camera = std::move(images.camera);
        taken.T_world_robot = pose.to_isometry();
        // The camera device's own intrinsics (its lens removed), not the robot file's pinhole.
        if (images.camera_intrinsics) robot.camera = *images.camera_intrinsics;
    } else {
        taken = take_simulated(args, pose, robot);
    }
    if (!taken.acquisition.ok()) {
        spdlog::error("the scanner took no image: {} ({})", to_string(taken.acquisition.status), taken.acquisition.detail);
        return kExitFailure;
    }
    const double acquire_s = seconds_since(start);
    start = std::chrono::steady_clock::now();
    const ProcessedScan scan = process_depth_image(std::move(taken.acquisition.image), taken.camera, robot);
    const double process_s = seconds_since(start);

    const Eigen::Isometry3d T_world_scanner = taken.T_world_robot * robot.T_robot_scanner;
    const Eigen::Isometry3d T_frame_scanner =
        args.frame == "sensor" ? Eigen::Isometry3d::Identity() : T_world_scanner;
    try {
        drivers::write_scan(out, scan.mesh, T_frame_scanner);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }

    if (!args.camera_out.empty() && taken.camera.empty()) {
        spdlog::warn("--camera-out: the camera gave no image, nothing written");
    } else if (!args.camera_out.empty()) {
        cv::Mat bgr;
        cv::cvtColor(cv::Mat(taken.camera.height, taken.camera.width, CV_8UC3, taken.camera.rgb.data()), bgr, cv::COLOR_RGB2BGR);
        std::vector<unsigned char> png;
        cv::imencode(".png", bgr, png);
        drivers::write_file_atomically(args.camera_out, std::string(png.begin(), png.end()));
    }

    std::size_t colored = 0;
    for (auto c : scan.mesh.has_camera_color) colored += c;
    const int cells = scan.image.size();
    std::printf("depth image: %d x %d = %d beams, %s\n", scan.image.rows, scan.image.cols, cells,
                args.devices ? "from the robot's RoSi devices"
                             : ("cone " + std::to_string(args.cone_deg) + " deg, seed " + std::to_string(args.seed)).c_str());
    std::printf("  unreflected (no echo within %.1f m): %d\n", scan.image.max_range_m,
                scan.unreflected_beams);
    std::printf("  invalid: out of range %d, mixed returns %d, robot body %d\n",
                scan.invalid.out_of_range, scan.invalid.mixed_return, scan.invalid.robot_body);
    std::printf("  valid points: %zu, triangles: %zu, camera-colored: %zu (%.1f%%)\n",
                scan.mesh.size(), scan.mesh.triangles.size(), colored,
                scan.mesh.size() ? 100.0 * colored / scan.mesh.size() : 0.0);
    if (!args.devices) std::printf("  simulated time: %.1f s\n", taken.time_s);
    std::printf("  compute: %s %.3f s, process %.3f s\n", args.devices ? "acquire" : "simulate", acquire_s, process_s);
    std::printf("wrote %s (%s frame)%s%s\n", out.string().c_str(), args.frame.c_str(),
                args.camera_out.empty() ? "" : " and the camera's image ", args.camera_out.c_str());
    return kExitOk;
}

}  // namespace

void register_scan_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<ScanArguments>();
    CLI::App* cmd = app.add_subcommand(
        "scan", "Take one RoSi depth image in a simulated world (or with the robot's devices: --devices) and "
                "write it, filtered, triangulated and colored, as PLY (mesh) or PCD (points)");
    add_world_options(*cmd, args->world);
    add_robot_option(*cmd, args->robot);
    cmd->add_option("--pose", args->pose,
                    "Robot pose X,Y,YAW on the floor: metres, metres, degrees (use --pose=-1,2,0 "
                    "for a negative X); with --devices where the robot stands (default 0,0,0)");
    cmd->add_option("--seed", args->seed, "Seed of the sensor noise (default 1)");
    cmd->add_option("--cone", args->cone_deg, "Viewing cone in degrees: 100 or 180 (default 180)")
        ->check(CLI::IsMember({100, 180}));
    cmd->add_option("--out", args->out, "Output file: .ply (triangles) or .pcd (points)")->required();
    cmd->add_option("--frame", args->frame,
                    "Frame of the output: world (default; the given pose) or sensor (the "
                    "scanner's own frame)")
        ->check(CLI::IsMember({"world", "sensor"}));
    cmd->add_option("--camera-out", args->camera_out,
                    "Also write the camera's image as PNG (with a scan in --frame sensor, a pair for station calibrate)");
    cmd->add_flag("--devices", args->devices,
                  "Take the image with the robot file's RoSi devices (its rosi: section and calibration file, "
                  "docs/ROBOT.md) instead of simulating a world, coloured by its camera_device where it names one");
    cmd->callback([&run, args] { run = [args] { return run_scan(*args); }; });
}

}  // namespace nbv::station
