#include "commands/replay_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <map>

#include "cli_support.hpp"
#include "nbv/drivers/io/session_files.hpp"
#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/registration/map_loop_closing.hpp"
#include "commands/replay_bag.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "registration_options.hpp"
#include "robot_options.hpp"

namespace nbv::station {
namespace {

struct ReplayArguments {
    std::string dir, format, out;
    BagReplayOptions bag;   ///< --format rosbag: the bag's topics
    std::string robot;      ///< --robot: the mount and body (rosbag)
    std::string loop_closing = "pose-graph";
    double loop_distance_m = 1.0;
    int loop_min_gap = 3;
    double overlap_distance_m = 8.0;
    bool overwrite = false;
    RegistrationArguments registration;
};

double rotation_deg(const Eigen::Isometry3d& T) {
    return rad_to_deg(Eigen::AngleAxisd(T.linear()).angle());
}

// Initial poses: DIR/poses.json where it exists, else the files' own, else none (identity steps).
std::vector<std::optional<Eigen::Isometry3d>> initial_poses(
    const std::filesystem::path& dir, const std::vector<drivers::RecordedScan>& scans) {
    std::vector<std::optional<Eigen::Isometry3d>> poses(scans.size());
    const std::filesystem::path json = dir / "poses.json";
    if (std::filesystem::exists(json)) {
        std::map<std::string, Eigen::Isometry3d> by_name;
        try {
            for (const auto& p : drivers::read_poses_json(json)) by_name[p.name] = p.T_map_scan;
        } catch (const drivers::FileError& e) {
            throw InputError(e.what());
        }
        for (std::size_t i = 0; i < scans.size(); ++i) {
            const auto it = by_name.find(scans[i].name);
            if (it != by_name.end()) poses[i] = it->second;
        }
        spdlog::info("initial poses from {}", json.string());
        return poses;
    }
    for (std::size_t i = 0; i < scans.size(); ++i) poses[i] = scans[i].T_map_scan;
    return poses;
}

// The scans of DIR in --format's files, with their initial poses.
ReplayInput load_files(const ReplayArguments& args, const NormalEstimationParams& normal_params) {
    const drivers::RecordedFormat format = [&] {
        try {
            return drivers::recorded_format_from_name(args.format);
        } catch (const drivers::FileError& e) {
            throw InputError(std::string("--format: ") + e.what());
        }
    }();
    if (!std::filesystem::is_directory(args.dir)) throw InputError(args.dir + ": not a folder of scans");
    std::vector<std::filesystem::path> files;
    try {
        files = drivers::list_recorded_scans(args.dir, format);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    spdlog::info("replaying {} scans from {}", files.size(), args.dir);
    std::vector<drivers::RecordedScan> scans(files.size());
    ReplayInput in;
    for (std::size_t i = 0; i < files.size(); ++i) {
        spdlog::info("reading {}/{}: {}", i + 1, files.size(), files[i].filename().string());
        in.clouds.push_back(load_surfels(files[i], format, normal_params, &scans[i]));
        in.names.push_back(scans[i].name);
    }
    in.initial = initial_poses(args.dir, scans);
    return in;
}

int run_replay(const ReplayArguments& args) {
    const std::filesystem::path out = args.out;
    if (std::filesystem::exists(out / "poses.json") && !args.overwrite) {
        throw InputError(out.string() + " already holds a session (poses.json); use --overwrite to replace it");
    }
    if (std::filesystem::exists(out) && !std::filesystem::is_directory(out)) {
        throw InputError("--out: " + out.string() + " exists and is not a directory");
    }
    if (!(args.loop_distance_m > 0) || args.loop_min_gap < 2 || !(args.overlap_distance_m > 0)) {
        throw InputError("--loop-distance and --overlap-distance must be positive, --loop-gap at least 2");
    }
    ScanMapParams map_params;
    map_params.icp = icp_params_from(args.registration);
    map_params.overlap_distance_m = args.overlap_distance_m;
    ReplayInput in = args.format == "rosbag" ? load_bag(args.dir, args.bag, args.robot)
                                             : load_files(args, normal_params_from(args.registration));
    const std::vector<std::optional<Eigen::Isometry3d>>& initial = in.initial;
    const std::size_t count = in.clouds.size();

    const auto start = std::chrono::steady_clock::now();
    ScanMap map(map_params);
    const LoopClosingMethod method =
        args.loop_closing == "slerp" ? LoopClosingMethod::Slerp : LoopClosingMethod::PoseGraph;
    for (std::size_t i = 0; i < count; ++i) {
        // The odometry step from the previous image, applied to its registered pose.
        Eigen::Isometry3d guess = initial[i].value_or(Eigen::Isometry3d::Identity());
        if (i > 0) {
            const Eigen::Isometry3d step =
                initial[i] && initial[i - 1] ? initial[i - 1]->inverse() * *initial[i]
                                             : Eigen::Isometry3d::Identity();
            guess = map.scan(static_cast<int>(i) - 1).T_map_scan * step;
        }
        const int index = map.add_scan(in.names[i], std::move(in.clouds[i]), guess);
        const MappedScan& s = map.scan(index);
        const Eigen::Isometry3d correction = guess.inverse() * s.T_map_scan;
        if (i == 0) {
            spdlog::info("scan {}/{} {}: defines the map frame", i + 1, count, s.name);
        } else if (s.registered) {
            spdlog::info("scan {}/{} {}: registered against {} images, {} iterations, rms {:.2f} cm, "
                         "correction {:.2f} cm {:.2f} deg",
                         i + 1, count, s.name, s.model_images.size(), s.registration.iterations,
                         100 * s.registration.rms_m, 100 * correction.translation().norm(),
                         rotation_deg(correction));
        } else {
            spdlog::warn("scan {}/{} {}: registration failed ({}); keeping its initial pose",
                         i + 1, count, s.name, s.failure);
        }
        if (args.loop_closing == "none") continue;
        for (int j : loop_candidates(map, index, args.loop_distance_m, args.loop_min_gap)) {
            const LoopClosure loop = close_loop(map, j, index, method);
            if (loop.closed) {
                spdlog::info("loop {} -> {} closed ({}): error {:.2f} cm {:.3f} deg before, "
                             "{:.2f} cm {:.3f} deg after", j, index, args.loop_closing,
                             100 * loop.error_before.translation().norm(),
                             rotation_deg(loop.error_before),
                             100 * loop.error_after.translation().norm(), rotation_deg(loop.error_after));
                break;
            }
            spdlog::info("loop {} -> {} not closed: {}", j, index, loop.failure);
        }
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::vector<drivers::SessionPose> poses;
    int registered = 0;
    for (std::size_t i = 0; i < map.size(); ++i) {
        const MappedScan& s = map.scan(static_cast<int>(i));
        poses.push_back({s.name, s.T_map_scan, s.registered, s.failure});
        registered += s.registered;
    }
    try {
        std::filesystem::create_directories(out);
        drivers::write_surfels(out / "model.ply", map.model());
        drivers::write_poses_json(out / "poses.json", poses);
        if (!in.meshes.empty()) std::filesystem::create_directories(out / "images");
        for (std::size_t i = 0; i < in.meshes.size(); ++i) {
            drivers::write_scan(out / "images" / (in.names[i] + ".ply"), in.meshes[i], Eigen::Isometry3d::Identity());
        }
    } catch (const std::filesystem::filesystem_error& e) {
        throw InputError(std::string("--out: ") + e.what());
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    std::printf("registered %d of %zu scans in %.2f s; wrote %s (poses.json, model.ply with %zu surfels)\n",
                registered, map.size(), seconds, out.string().c_str(), map.model().size());
    return registered == static_cast<int>(map.size()) ? kExitOk : kExitFailure;
}

}  // namespace

void register_replay_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<ReplayArguments>();
    CLI::App* cmd = app.add_subcommand(
        "replay",
        "Register a recorded sequence (one file per scan in DIR, in name order) from its initial "
        "poses (DIR/poses.json, else the files' own, e.g. 3DTK .pose), or the depth images of a ROS "
        "bag (--format rosbag: a rotating scanner's LaserScan lines and JointState, the odometry as "
        "the guesses; docs/ROS.md), close loops, and write a session: SESSION/poses.json (corrected "
        "T_map_scan) and SESSION/model.ply (and SESSION/images/ from a bag). Exit 0 when every scan "
        "registered, 1 when some kept their initial pose");
    cmd->add_option("DIR", args->dir, "Folder of scans, or with --format rosbag the bag")->required()->check(CLI::ExistingPath);
    cmd->add_option("--format", args->format, "Scan files: 3dtk (scanNNN.3d + .pose), pcd or ply; or rosbag (DIR is a .bag)")
        ->required()
        ->check(CLI::IsMember({"3dtk", "pcd", "ply", "rosbag"}));
    add_bag_replay_options(*cmd, args->bag);
    add_robot_option(*cmd, args->robot);
    cmd->add_option("--out", args->out, "Session folder to write")->required();
    cmd->add_option("--loop-closing", args->loop_closing,
                    "How loops are closed: pose-graph (default; Ceres over all constraints), "
                    "slerp (the paper's distribution along the loop) or none")
        ->check(CLI::IsMember({"pose-graph", "slerp", "none"}));
    cmd->add_option("--loop-distance", args->loop_distance_m,
                    "A scan this close (m) to an earlier one closes a loop (default 1.0)");
    cmd->add_option("--loop-gap", args->loop_min_gap,
                    "Scans at least this many apart in the sequence form a loop (default 3)");
    cmd->add_option("--overlap-distance", args->overlap_distance_m,
                    "Registered scans within this distance (m) form the model a new scan is "
                    "registered against (default 8)");
    cmd->add_flag("--overwrite", args->overwrite, "Replace an existing session in --out");
    add_registration_options(*cmd, args->registration);
    cmd->callback([&run, args] { run = [args] { return run_replay(*args); }; });
}

}  // namespace nbv::station
