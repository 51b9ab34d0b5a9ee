#include "commands/explore_arguments.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "cli_support.hpp"
#include "commands/command_files.hpp"
#include "commands/explore_resume.hpp"
#include "commands/explore_rig.hpp"
#include "exploration_summary.hpp"
#include "live_session.hpp"
#include "run_options.hpp"
#include "nbv/drivers/io/grid_files.hpp"
#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/drivers/io/session_files.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/exploration/frontier_planner.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "session_dir.hpp"
#include "signal_watch.hpp"
#include "web/live_views.hpp"
#include "web/operator_loop.hpp"
#include "web/web_server.hpp"
#include "robot_options.hpp"
#include "world_options.hpp"

namespace nbv::station {
namespace {


/// Where the robot starts when --start is not given: room A of the built-in building, else the
/// place of the world with the most room around it (sampled every 0.25 m).
Pose2 default_start(const WorldArguments& world, const drivers::WorldMesh& mesh, const RobotDescription& robot) {
    if (world.path.empty()) return {4.6, 4.0, 0.0};
    const drivers::ObstacleMap map(mesh, robot.height_m);
    const Eigen::AlignedBox3f b = mesh.bounds();
    Pose2 best{};
    double most = -1.0;
    for (double y = b.min().y(); y <= b.max().y(); y += 0.25) {
        for (double x = b.min().x(); x <= b.max().x(); x += 0.25) {
            const double c = map.clearance_m({x, y});
            if (c > most) most = c, best = {x, y, 0.0};
        }
    }
    return best;
}

/// The web station around a mission: the operator loop, its pictures and the HTTP server, with
/// Ctrl-C ending the mission cleanly (the session is written) instead of the program.
struct WebStation {
    WebStation(Mission& mission, const ExploreArguments& args, SignalWatch& signals)
        : signals(signals),
          loop(mission, OperatorLoopOptions{args.auto_approve}),
          views(loop),
          server(loop, views, web_options(args.web, args.web_names)) {
        signals.on_signal([this] { loop.shut_down(); });
        std::printf("web station: %s\ntoken: %s\nto command, open %s#token=%s\n%s\n", server.url().c_str(),
                    server.token().c_str(), server.url().c_str(), server.token().c_str(),
                    args.auto_approve ? "every proposal is approved by the station (--auto)"
                                      : "before each move the robot waits for the operator's approval");
        std::fflush(stdout);
    }
    ~WebStation() {
        signals.on_signal({});
        server.stop();
        views.stop();
    }
    SignalWatch& signals;
    OperatorLoop loop;
    LiveViews views;
    WebServer server;
};

/// Ctrl-C (and SIGTERM) interrupt the mission: the scan or drive under way is cut short, and
/// the session is written. Taken before any thread starts (the world's ray tracer makes some),
/// so that none of them dies of it.
std::unique_ptr<SignalWatch> watch_signals(const ExploreArguments& args) {
    if (!args.web.empty()) {
        web_options(args.web, args.web_names);  // a malformed address fails here, before anything is made
        use_one_renderer_thread();
    }
    return std::make_unique<SignalWatch>();
}

std::unique_ptr<ExplorationPlanner> make_planner(const RunOptions& options) {
    if (options.planner == "frontier") {
        FrontierParams p;
        p.ring_images = options.ring_images;
        return std::make_unique<FrontierPlanner>(p);
    }
    NbvParams p;
    p.ring_images = options.ring_images;
    return std::make_unique<NbvPlanner>(p);
}

/// `floor_z_m`: the floor's height in the map frame (the world's floor, or 0 on devices: the map
/// frame is then the base's odometry frame, on the floor it stands on).
MissionParams mission_params(const RunOptions& options, double floor_z_m) {
    MissionParams params;
    params.max_scans = options.max_scans;
    params.max_mission_time_s = 60.0 * options.max_mission_time_min;
    params.grid.floor_z_m = floor_z_m;
    params.loop_closing = options.loop_closing == "pose-graph" ? LoopClosingMethod::PoseGraph : LoopClosingMethod::Slerp;
    return params;
}

/// The robot (simulated in `world`, or the devices; world null), the planner and the mission,
/// fresh or resumed from `resume`. `robot` takes a camera device's intrinsics.
struct MissionRig {
    std::unique_ptr<ExploreRig> robot;
    std::unique_ptr<ExplorationPlanner> planner;
    std::unique_ptr<Mission> mission;
};

std::unique_ptr<ExploreRig> open_robot(const ExploreArguments& args, const RunOptions& options, RobotDescription& robot,
                                       const drivers::WorldMesh* world, const std::optional<ResumePoint>& resume) {
    if (options.ros) {
        return ros_rig(resume ? resume->checkpoint.estimate : options.start, robot, resume ? resume->ros_odometry : std::nullopt,
                       {args.record, options.ros_robot, !resume && args.robot.empty()});
    }
    if (options.on_devices()) {
        return device_rig(options.devices_robot_file, resume ? resume->checkpoint.estimate : options.start, robot,
                          resume ? resume->base_reading : std::nullopt);
    }
    drivers::SimulationConfig config = drivers::simulation_for(robot, options.seed);
    if (resume) config.counters = resume->counters;
    config.pace = args.sim_pace;
    try {
        return simulated_rig(*world, resume ? resume->true_pose : options.start, robot, config);
    } catch (const std::invalid_argument& e) {
        throw InputError(std::string(resume ? "resume.json's true pose: " : "--start: ") + e.what());
    }
}

MissionRig make_rig(const ExploreArguments& args, const RunOptions& options, RobotDescription& robot,
                    const drivers::WorldMesh* world, const std::filesystem::path& partial, std::optional<ResumePoint>& resume) {
    MissionRig rig;
    try {
        rig.robot = open_robot(args, options, robot, world, resume);
    } catch (const std::exception&) {
        if (!resume) std::filesystem::remove_all(partial);  // nothing was begun
        throw;
    }
    // A robot on devices may have moved after the checkpoint (its base counted it): the
    // estimate moves on by that.
    if (resume) move_checkpoint(resume->checkpoint, rig.robot->moved_since_checkpoint(), robot.odometry);
    rig.planner = make_planner(options);
    const MissionParams params = mission_params(options, world ? world->floor_z() : 0.0);
    ExploreRig& r = *rig.robot;
    try {
        rig.mission = resume ? std::make_unique<Mission>(r.scanner(), r.camera(), r.base(), robot, *rig.planner, params,
                                                         resume->checkpoint, std::move(resume->clouds))
                             : std::make_unique<Mission>(r.scanner(), r.camera(), r.base(), robot, *rig.planner, params);
    } catch (const std::invalid_argument& e) {
        throw InputError(std::string("cannot resume: ") + e.what());
    }
    return rig;
}

/// What the mission came to, for the terminal.
void print_end(const nlohmann::json& summary, const Mission& mission, double compute_time_s,
               const std::filesystem::path& out) {
    std::printf("%s after %zu images, %.1f m, %.1f min of mission time (%.1f s compute): %s\nwrote %s\n",
                summary["finished"].get<bool>() ? "finished" : "stopped", mission.map().size(),
                mission.path_length_m(), mission.mission_time_s() / 60.0, compute_time_s,
                mission.end_reason().c_str(), out.string().c_str());
    const nlohmann::json& left = summary["remaining"];
    std::printf("unknown space left: %d frontiers, %.1f m; within reach: %d, %.1f m\n",
                left["frontiers"].get<int>(), left["frontier_m"].get<double>(),
                left["reachable_frontiers"].get<int>(), left["reachable_frontier_m"].get<double>());
    std::fflush(stdout);
}

/// One exploration, fresh or resumed, to its end: the mission with its session written as it
/// goes, driven by itself or through the web station; the session moved into place at the end.
int explore(const ExploreArguments& args, const RunOptions& options, RobotDescription robot,
            const drivers::WorldMesh* world, const std::filesystem::path& partial, std::unique_ptr<SignalWatch> signals,
            std::optional<ResumePoint> resume) {
    const auto begin = std::chrono::steady_clock::now();
    const MissionRig rig = make_rig(args, options, robot, world, partial, resume);
    Mission& mission = *rig.mission;
    const ExploreRig& on = *rig.robot;
    std::function<void(const TakenImage&)> web_images;  // the web station's copy, when there is one
    // The session on disk as the mission goes (live_session.hpp); a simulator's truth beside it
    // for evaluation tools only.
    LiveSession session = resume ? LiveSession(partial, resume->truth, mission.map().size())
                                 : LiveSession(partial, run_options_json(options), robot);
    RunFacts facts;
    facts.world = options.on_devices() ? "the devices of " + options.devices_robot_file
                  : options.ros               ? "a ROS robot"
                  : options.world.path.empty() ? "built-in building" : options.world.path;
    facts.start = options.start;
    facts.seed = options.seed;
    facts.robot = robot.name;
    const double earlier_compute_s = resume ? resume->compute_time_s : 0.0;
    const auto compute_time_s = [&] {
        return earlier_compute_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    };
    mission.on_image([&](const TakenImage& image) {
        session.add_image(mission, image, on.true_pose(), on.checkpoint_state());
        rig.robot->image_taken(image);
        if (web_images) web_images(image);
    });
    spdlog::info("{} with the {} planner from ({:.2f}, {:.2f}, {:.0f} deg), {}, {}, at most {:.0f} min of mission time{}",
                 resume ? "resuming the exploration" : "exploring", rig.planner->name(), options.start.x_m, options.start.y_m,
                 rad_to_deg(options.start.yaw_rad),
                 options.on_devices() ? "on the robot's devices" : options.ros ? "on the ROS robot" : "seed " + std::to_string(options.seed),
                 options.max_scans > 0 ? "at most " + std::to_string(options.max_scans) + " images" : "no image limit",
                 options.max_mission_time_min,
                 args.web.empty() ? "" : args.auto_approve ? ", watched on the web" : ", supervised on the web");
    const auto on_step = [&](const Proposal& p, const Outcome& o) {
        const Pose2 at = mission.pose();
        spdlog::info("[{:2d} images, {:5.1f} min, {:5.1f} m] {}: {}{}", mission.map().size(),
                     mission.mission_time_s() / 60.0, mission.path_length_m(), to_string(p.mode), p.reason,
                     o.completed ? "" : " -- FAILED: " + o.failure);
        spdlog::debug("  now at ({:.2f}, {:.2f}, {:.0f} deg)", at.x_m, at.y_m, rad_to_deg(at.yaw_rad));
        facts.compute_time_s = compute_time_s();
        session.step(mission, facts, on.checkpoint_state());
        rig.robot->show(mission);
    };
    std::unique_ptr<WebStation> web;
    std::shared_ptr<void> robot_commands;  // the robot's own command channel; let go before the web station
    if (args.web.empty()) {
        signals->on_signal([&] { mission.interrupt("interrupted by a signal (Ctrl-C or SIGTERM)"); });
        mission.run(on_step);
        signals->on_signal({});
    } else {
        try {
            web = std::make_unique<WebStation>(mission, args, *signals);
        } catch (const std::runtime_error& e) {
            if (!resume) std::filesystem::remove_all(partial);
            throw InputError(std::string("--web: ") + e.what());
        }
        web_images = [&](const TakenImage& image) { web->loop.add_image(image); };
        robot_commands = rig.robot->take_commands(web->loop);
        web->loop.run(on_step);
    }
    facts.compute_time_s = compute_time_s();
    const nlohmann::json summary = session.finish(mission, facts);
    spdlog::debug("writing the session as it went took {:.2f} s", session.write_seconds());
    const std::filesystem::path out = args.resume.empty() ? args.out : args.resume;
    finish_session(partial, out);
    print_end(summary, mission, facts.compute_time_s, out);
    if (web && !args.exit_when_done && !signals->fired()) {
        std::printf("the web station goes on showing the session at %s until Ctrl-C\n", web->server.url().c_str());
        std::fflush(stdout);
        signals->wait();
    }
    if (summary["finished"].get<bool>()) return kExitOk;
    return is_limit(mission.end()) ? kExitLimit : kExitFailure;
}

}  // namespace

int run_explore(const ExploreArguments& args) {
    std::unique_ptr<SignalWatch> signals = watch_signals(args);
    if (!args.resume.empty()) {
        ResumePoint resume = read_resume_point(args.resume);
        const RunOptions options = resume.options;
        const RobotDescription robot = resume.robot;
        const std::filesystem::path partial = resume.partial;
        if (options.on_robot()) return explore(args, options, robot, nullptr, partial, std::move(signals), std::move(resume));
        WorldArguments world_args = resume.options.world;
        world_args.start_xy = resume.options.start.translation();
        const drivers::WorldMesh world = load_world_from(world_args);
        return explore(args, options, robot, &world, partial, std::move(signals), std::move(resume));
    }
    if (args.devices && args.robot.empty()) {
        throw InputError("--devices needs --robot: the robot file that names the devices (docs/ROBOT.md)");
    }
    const RobotDescription robot = load_robot(args.robot);  // a bad file fails before the session is begun
    const std::filesystem::path partial = begin_session(args.out, args.force);
    std::optional<Pose2> given_start;
    if (!args.start.empty()) given_start = parse_pose2(args.start, "--start");
    RunOptions options;
    std::optional<drivers::WorldMesh> world;
    if (args.devices || args.ros) {
        if (args.devices) options.devices_robot_file = std::filesystem::absolute(args.robot).string();
        options.ros = args.ros;
        options.ros_robot = {args.ros_base == "goals", args.ros_rosi_angle == "tf", args.ros_cloud, args.ros_camera_raw};
        options.start = given_start.value_or(Pose2{});  // the map frame: where the robot stands
    } else {
        WorldArguments world_args = args.world;
        if (given_start) world_args.start_xy = given_start->translation();
        world = load_world_from(world_args);
        options.world = args.world;
        options.start = given_start ? *given_start : default_start(args.world, *world, robot);
    }
    options.planner = args.planner;
    options.seed = args.seed;
    options.max_scans = args.max_scans;
    options.max_mission_time_min = args.max_mission_time_min;
    options.ring_images = args.ring_images;
    options.loop_closing = args.loop_closing;
    return explore(args, options, robot, world ? &*world : nullptr, partial, std::move(signals), std::nullopt);
}


}  // namespace nbv::station
