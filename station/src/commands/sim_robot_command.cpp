#include "commands/sim_robot_command.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <map>
#include <memory>

#include "cli_support.hpp"
#include "robot_options.hpp"
#include "signal_watch.hpp"
#include "world_options.hpp"
#ifdef NBV_HAVE_ROS
#include "nbv/drivers/ros/sim_robot_node.hpp"
#endif

namespace nbv::station {
namespace {

struct SimRobotArguments {
    WorldArguments world;
    std::string robot;
    std::string start = "0,0,0";
    std::uint64_t seed = 1;
    bool ros = false;
    std::string node_name = "nbv_sim_robot";
    double rate_hz = 50.0;
    std::vector<std::string> remappings;  ///< --remap FROM:=TO
    std::string unit = "rosi";            ///< --unit
};

int run_sim_robot(const SimRobotArguments& args) {
    if (!args.ros) throw InputError("sim-robot: give --ros (the only transport so far)");
    std::map<std::string, std::string> remap;
    for (const std::string& r : args.remappings) {
        const std::size_t at = r.find(":=");
        if (at == std::string::npos || at == 0 || at + 2 == r.size()) {
            throw InputError("--remap: '" + r + "' is no ROS remapping FROM:=TO");
        }
        remap[r.substr(0, at)] = r.substr(at + 2);
    }
#ifdef NBV_HAVE_ROS
    SignalWatch signals;  // before any thread starts
    const RobotDescription robot = load_robot(args.robot);
    const Pose2 start = parse_pose2(args.start, "--start");
    WorldArguments world_args = args.world;
    world_args.start_xy = start.translation();
    const drivers::WorldMesh world = load_world_from(world_args);
    std::unique_ptr<drivers::SimulatedRobot> sim;
    try {
        // Its odometry drifts in the ROS node (per motion, SegmentOdometry), not per tick here.
        drivers::SimulationConfig simulation = drivers::simulation_for(robot, args.seed);
        simulation.base.distance_noise_per_m = simulation.base.heading_drift_rad_per_m = simulation.base.turn_noise = 0.0;
        sim = std::make_unique<drivers::SimulatedRobot>(world, start, robot, simulation);
    } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--start: ") + e.what());
    }
    std::shared_ptr<drivers::RosNode> node;
    try {
        node = drivers::RosNode::start(args.node_name, remap);
    } catch (const std::runtime_error& e) {
        spdlog::error("{}", e.what());
        return kExitFailure;
    }
    drivers::SimRobotNodeConfig config;
    config.rate_hz = args.rate_hz;
    config.max_speed_mps = robot.max_speed_mps;
    config.max_turn_rate_rad_s = robot.max_turn_rate_rad_s;
    config.seed = args.seed;
    config.odometry = robot.odometry;
    config.unit = args.unit == "nodding" ? drivers::SimUnit::Nodding : drivers::SimUnit::Rosi;
    drivers::SimRobotNode robot_node(node, *sim, world, robot, config);
    std::atomic<bool> stop{false};
    signals.on_signal([&] { stop.store(true); });
    spdlog::info("the simulated robot '{}' is ROS node '{}' at ({:.2f}, {:.2f}, {:.0f} deg): cmd_vel in; odom, tf, the "
                 "{}'s scan and joint_states, and truth out",
                 robot.name, args.node_name, start.x_m, start.y_m, rad_to_deg(start.yaw_rad),
                 args.unit == "nodding" ? "nodding unit" : "RoSi");
    robot_node.run(stop);
    spdlog::info("stopped: {} ticks stopped by a contact", robot_node.contacts());
    return kExitOk;
#else
    throw InputError("sim-robot --ros: this station was built without ROS 1 (roscpp not found; scripts/setup.sh installs it)");
#endif
}

}  // namespace

void register_sim_robot_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<SimRobotArguments>();
    CLI::App* cmd = app.add_subcommand(
        "sim-robot", "Run the simulated robot in a world as a ROS 1 robot (--ros) until Ctrl-C: it obeys cmd_vel "
                     "(geometry_msgs/Twist) and publishes odom (nav_msgs/Odometry), tf odom -> base_link, its RoSi's "
                     "lines (sensor_msgs/LaserScan on scan) and turn (sensor_msgs/JointState on joint_states) and, for "
                     "evaluation only, its true pose on truth (docs/ROS.md)");
    add_world_options(*cmd, args->world);
    add_robot_option(*cmd, args->robot);
    cmd->add_option("--start", args->start, "Start pose X,Y,YAW (m, m, deg; default 0,0,0)");
    cmd->add_option("--seed", args->seed, "Seed of the odometry and range noise (default 1)");
    cmd->add_flag("--ros", args->ros, "Speak ROS 1 (the master from ROS_MASTER_URI)");
    cmd->add_option("--node-name", args->node_name, "The ROS node's name (default nbv_sim_robot)");
    cmd->add_option("--rate", args->rate_hz, "Control and odometry rate in Hz (default 50)")->check(CLI::Range(1.0, 1000.0));
    cmd->add_option("--remap", args->remappings, "A ROS remapping FROM:=TO of a topic or frame name (repeatable), e.g. "
                                                 "--remap cmd_vel:=/robot/cmd_vel");
    cmd->add_option("--unit", args->unit,
                    "The scanner's unit: rosi (the LMS's plane turned about its middle beam, the paper's) or nodding "
                    "(the plane level at rest, tilted +-50 deg about the scanner's right axis every 4 s, as a tilting "
                    "Hokuyo; default rosi)")
        ->check(CLI::IsMember({"rosi", "nodding"}));
    cmd->callback([&run, args] { run = [args] { return run_sim_robot(*args); }; });
}

}  // namespace nbv::station
