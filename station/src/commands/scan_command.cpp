#include "commands/scan_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "cli_support.hpp"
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
};

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int run_scan(const ScanArguments& args) {
    const Pose2 pose = parse_pose2(args.pose, "--pose");
    const std::filesystem::path out = args.out;
    check_output_path(out);
    try {
        drivers::scan_format_from_extension(out);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    WorldArguments world_args = args.world;
    world_args.start_xy = pose.translation();
    const drivers::WorldMesh world = load_world_from(world_args);

    const RobotDescription robot = load_robot(args.robot);
    drivers::SimulationConfig config = drivers::simulation_for(robot, args.seed);
    config.scanner.geometry.cone_rad = deg_to_rad(args.cone_deg);
    std::unique_ptr<drivers::SimulatedRobot> sim;
    try {
        sim = std::make_unique<drivers::SimulatedRobot>(world, pose, robot, config);
    } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--pose: ") + e.what());
    }

    auto start = std::chrono::steady_clock::now();
    Acquisition taken = sim->scanner().acquire();
    if (!taken.ok()) {
        spdlog::error("the scanner took no image: {} ({})", to_string(taken.status), taken.detail);
        return kExitFailure;
    }
    DepthImage image = std::move(taken.image);
    const RgbImage camera_image = sim->camera().capture();
    const double simulate_s = seconds_since(start);
    start = std::chrono::steady_clock::now();
    const ProcessedScan scan = process_depth_image(std::move(image), camera_image, robot);
    const double process_s = seconds_since(start);

    // The engine's estimate of where the scan was taken: the given pose (odometry at the start).
    const Eigen::Isometry3d T_world_scanner =
        sim->base().odometry().to_isometry(world.floor_z()) * robot.T_robot_scanner;
    const Eigen::Isometry3d T_frame_scanner =
        args.frame == "sensor" ? Eigen::Isometry3d::Identity() : T_world_scanner;
    try {
        drivers::write_scan(out, scan.mesh, T_frame_scanner);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }

    std::size_t colored = 0;
    for (auto c : scan.mesh.has_camera_color) colored += c;
    const int cells = scan.image.size();
    std::printf("depth image: %d x %d = %d beams, cone %d deg, seed %llu\n", scan.image.rows,
                scan.image.cols, cells, args.cone_deg, static_cast<unsigned long long>(args.seed));
    std::printf("  unreflected (no echo within %.1f m): %d\n", scan.image.max_range_m,
                scan.unreflected_beams);
    std::printf("  invalid: out of range %d, mixed returns %d, robot body %d\n",
                scan.invalid.out_of_range, scan.invalid.mixed_return, scan.invalid.robot_body);
    std::printf("  valid points: %zu, triangles: %zu, camera-colored: %zu (%.1f%%)\n",
                scan.mesh.size(), scan.mesh.triangles.size(), colored,
                scan.mesh.size() ? 100.0 * colored / scan.mesh.size() : 0.0);
    std::printf("  simulated time: %.1f s; compute: simulate %.3f s, process %.3f s\n",
                sim->base().time_s(), simulate_s, process_s);
    std::printf("wrote %s (%s frame)\n", out.string().c_str(), args.frame.c_str());
    return kExitOk;
}

}  // namespace

void register_scan_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<ScanArguments>();
    CLI::App* cmd = app.add_subcommand(
        "scan", "Take one RoSi depth image in a simulated world and write it, filtered, "
                "triangulated and colored, as PLY (mesh) or PCD (points)");
    add_world_options(*cmd, args->world);
    add_robot_option(*cmd, args->robot);
    cmd->add_option("--pose", args->pose,
                    "Robot pose X,Y,YAW on the floor: metres, metres, degrees (use --pose=-1,2,0 "
                    "for a negative X)")
        ->required();
    cmd->add_option("--seed", args->seed, "Seed of the sensor noise (default 1)");
    cmd->add_option("--cone", args->cone_deg, "Viewing cone in degrees: 100 or 180 (default 180)")
        ->check(CLI::IsMember({100, 180}));
    cmd->add_option("--out", args->out, "Output file: .ply (triangles) or .pcd (points)")->required();
    cmd->add_option("--frame", args->frame,
                    "Frame of the output: world (default; the given pose) or sensor (the "
                    "scanner's own frame)")
        ->check(CLI::IsMember({"world", "sensor"}));
    cmd->callback([&run, args] { run = [args] { return run_scan(*args); }; });
}

}  // namespace nbv::station
