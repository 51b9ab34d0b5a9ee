#include "commands/explore_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "cli_support.hpp"
#include "commands/command_files.hpp"
#include "exploration_summary.hpp"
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

struct ExploreArguments {
    WorldArguments world;
    std::string start;
    std::string planner = "nbv";
    std::uint64_t seed = 1;
    int max_scans = 0;                 // no limit
    double max_mission_time_min = 240.0;
    int ring_images = 3;
    std::string loop_closing = "slerp";
    std::string out;
    bool force = false;
    std::string web;            ///< HOST:PORT: supervised through the web station
    std::vector<std::string> web_names;  ///< more host names it answers to
    bool auto_approve = false;  ///< with --web: the station approves every proposal itself
    bool exit_when_done = false;
    std::string robot;  ///< --robot: the robot file
};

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

std::string ply_name(const std::string& image) { return image + ".ply"; }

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

int run_explore(const ExploreArguments& args) {
    const auto begin = std::chrono::steady_clock::now();
    // Supervised: Ctrl-C ends the mission and the session is written. Taken before any thread
    // starts (the world's ray tracer makes some), so that none of them dies of it.
    std::unique_ptr<SignalWatch> signals;
    if (!args.web.empty()) {
        web_options(args.web, args.web_names);  // a malformed address fails here, before anything is made
        use_one_renderer_thread();
        signals = std::make_unique<SignalWatch>();
    }
    const std::filesystem::path out = args.out;
    const RobotDescription robot = load_robot(args.robot);  // a bad file fails before the session is begun
    const std::filesystem::path partial = begin_session(out, args.force);
    std::optional<Pose2> given_start;
    if (!args.start.empty()) given_start = parse_pose2(args.start, "--start");
    WorldArguments world_args = args.world;
    if (given_start) world_args.start_xy = given_start->translation();
    const drivers::WorldMesh world = load_world_from(world_args);
    const Pose2 start = given_start ? *given_start : default_start(args.world, world, robot);

    const drivers::SimulationConfig config = drivers::simulation_for(robot, args.seed);
    std::unique_ptr<drivers::SimulatedRobot> sim;
    try {
        sim = std::make_unique<drivers::SimulatedRobot>(world, start, robot, config);
    } catch (const std::invalid_argument& e) {
        std::filesystem::remove_all(partial);
        throw InputError(std::string("--start: ") + e.what());
    }
    std::unique_ptr<ExplorationPlanner> planner;
    if (args.planner == "frontier") {
        FrontierParams p;
        p.ring_images = args.ring_images;
        planner = std::make_unique<FrontierPlanner>(p);
    } else {
        NbvParams p;
        p.ring_images = args.ring_images;
        planner = std::make_unique<NbvPlanner>(p);
    }
    MissionParams params;
    params.max_scans = args.max_scans;
    params.max_mission_time_s = 60.0 * args.max_mission_time_min;
    params.grid.floor_z_m = world.floor_z();  // the map frame is the world's: the start pose's
    params.loop_closing = args.loop_closing == "pose-graph" ? LoopClosingMethod::PoseGraph : LoopClosingMethod::Slerp;
    Mission mission(sim->scanner(), sim->camera(), sim->base(), robot, *planner, params);
    std::function<void(const TakenImage&)> web_images;  // the web station's copy, when there is one
    // The simulator's truth, kept beside the session for evaluation tools only.
    nlohmann::json truth = nlohmann::json::array();
    mission.on_image([&](const TakenImage& image) {
        drivers::write_scan(partial / "images" / ply_name(image.name), image.scan->mesh, Eigen::Isometry3d::Identity());
        const Pose2 t = sim->true_pose();
        truth.push_back({{"name", image.name}, {"x", t.x_m}, {"y", t.y_m}, {"yaw_deg", rad_to_deg(t.yaw_rad)}});
        if (web_images) web_images(image);
    });
    spdlog::info("exploring with the {} planner from ({:.2f}, {:.2f}, {:.0f} deg), seed {}, {}, at most {:.0f} min of mission time{}",
                 planner->name(), start.x_m, start.y_m, rad_to_deg(start.yaw_rad), args.seed,
                 args.max_scans > 0 ? "at most " + std::to_string(args.max_scans) + " images" : "no image limit",
                 args.max_mission_time_min,
                 args.web.empty() ? "" : args.auto_approve ? ", watched on the web" : ", supervised on the web");
    const auto on_step = [&](const Proposal& p, const Outcome& o) {
        const Pose2 at = mission.pose();
        spdlog::info("[{:2d} images, {:5.1f} min, {:5.1f} m] {}: {}{}", mission.map().size(),
                     mission.mission_time_s() / 60.0, mission.path_length_m(), to_string(p.mode), p.reason,
                     o.completed ? "" : " -- FAILED: " + o.failure);
        spdlog::debug("  now at ({:.2f}, {:.2f}, {:.0f} deg)", at.x_m, at.y_m, rad_to_deg(at.yaw_rad));
    };
    std::unique_ptr<WebStation> web;
    if (args.web.empty()) {
        mission.run(on_step);
    } else {
        try {
            web = std::make_unique<WebStation>(mission, args, *signals);
        } catch (const std::runtime_error& e) {
            std::filesystem::remove_all(partial);
            throw InputError(std::string("--web: ") + e.what());
        }
        web_images = [&](const TakenImage& image) { web->loop.add_image(image); };
        web->loop.run(on_step);
    }
    std::vector<drivers::SessionPose> poses;
    for (std::size_t i = 0; i < mission.map().size(); ++i) {
        const MappedScan& s = mission.map().scan(static_cast<int>(i));
        poses.push_back({s.name, s.T_map_scan, s.registered || i == 0, s.failure});
    }
    drivers::write_poses_json(partial / "poses.json", poses);
    drivers::write_file_atomically(partial / "robot.yaml", drivers::robot_file_text(robot));
    drivers::write_grid_map(partial, mission.grid());
    std::vector<unsigned char> png;
    cv::imencode(".png", drivers::grid_attribute_image(mission.grid(), 2), png);
    drivers::write_file_atomically(partial / "grid_attributes.png", std::string(png.begin(), png.end()));
    RunFacts facts;
    facts.world = args.world.path.empty() ? "built-in building" : args.world.path;
    facts.start = start;
    facts.seed = args.seed;
    facts.robot = robot.name;
    facts.compute_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    const nlohmann::json summary = exploration_summary(mission, facts);
    drivers::write_file_atomically(partial / "summary.json", summary.dump(2) + "\n");
    drivers::write_file_atomically(partial / "truth.json",
                                   nlohmann::json{{"format", "nbv-simulator-truth"}, {"version", 1},
                                                  {"note", "true robot poses at each image; for evaluation only"},
                                                  {"images", truth}}.dump(2) + "\n");
    finish_session(partial, out);
    std::printf("%s after %zu images, %.1f m, %.1f min of mission time (%.1f s compute): %s\nwrote %s\n",
                summary["finished"].get<bool>() ? "finished" : "stopped", mission.map().size(),
                mission.path_length_m(), mission.mission_time_s() / 60.0, facts.compute_time_s,
                mission.end_reason().c_str(), out.string().c_str());
    const nlohmann::json& left = summary["remaining"];
    std::printf("unknown space left: %d frontiers, %.1f m; within reach: %d, %.1f m\n",
                left["frontiers"].get<int>(), left["frontier_m"].get<double>(),
                left["reachable_frontiers"].get<int>(), left["reachable_frontier_m"].get<double>());
    std::fflush(stdout);
    if (web && !args.exit_when_done && !signals->fired()) {
        std::printf("the web station goes on showing the session at %s until Ctrl-C\n", web->server.url().c_str());
        std::fflush(stdout);
        signals->wait();
    }
    if (summary["finished"].get<bool>()) return kExitOk;
    return is_limit(mission.end()) ? kExitLimit : kExitFailure;
}

}  // namespace

void register_explore_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<ExploreArguments>();
    CLI::App* cmd = app.add_subcommand(
        "explore", "Explore a simulated world autonomously to Finished and write the session: every "
                   "depth image with its estimated pose, grid.png + grid.yaml, summary.json");
    add_world_options(*cmd, args->world);
    add_robot_option(*cmd, args->robot);
    cmd->add_option("--start", args->start,
                    "Start pose X,Y,YAW (m, m, deg); it becomes the map frame. Default: room A of the "
                    "built-in building, else the place with the most room around it");
    cmd->add_option("--planner", args->planner,
                    "nbv (the paper's next-best-view strategy, default) or frontier (nearest frontier, "
                    "Yamauchi 1997, a full set of images at each goal)")
        ->check(CLI::IsMember({"nbv", "frontier"}));
    cmd->add_option("--seed", args->seed, "Seed of the sensor and odometry noise (default 1)");
    cmd->add_option("--max-scans", args->max_scans,
                    "Stop after this many depth images (default 0: no limit); a stop for any limit "
                    "is said in summary.json (\"end\") and by exit code 3")
        ->check(CLI::Range(0, 100000));
    cmd->add_option("--max-mission-time", args->max_mission_time_min,
                    "Stop after this much mission time, in minutes of the base's clock (driving, turning, "
                    "imaging; default 240): the safety limit")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--ring-images", args->ring_images,
                    "Images per full turn at one place (FastRoomScan's n, and the frontier baseline's "
                    "set; default 3: the 180 deg cone overlaps 60 deg)")
        ->check(CLI::Range(2, 12));
    cmd->add_option("--loop-closing", args->loop_closing, "How a ring's loop is closed: slerp (the paper's, default) or pose-graph")
        ->check(CLI::IsMember({"slerp", "pose-graph"}));
    cmd->add_option("--out", args->out, "The session folder to write (created; see --force)")->required();
    cmd->add_flag("--force", args->force, "Replace an existing session in --out (never a folder that holds anything else)");
    cmd->add_option("--web", args->web,
                    "Serve the web station on HOST:PORT (e.g. 127.0.0.1:8080; port 0 picks a free one) and "
                    "wait for the operator's approval before each move; prints the address and the operator "
                    "token (a line 'token: TOKEN')");
    add_web_name_option(*cmd, args->web_names);
    cmd->add_flag("--auto", args->auto_approve, "With --web: approve every proposal without waiting (watch only)");
    cmd->add_flag("--exit-when-done", args->exit_when_done,
                  "With --web: exit once the session is written instead of serving it until Ctrl-C");
    cmd->callback([&run, args] { run = [args] { return run_explore(*args); }; });
}

}  // namespace nbv::station
