#include "commands/explore_command.hpp"

#include "cli_support.hpp"
#include "commands/command_files.hpp"
#include "commands/explore_arguments.hpp"
#include "robot_options.hpp"
#include "run_options.hpp"
#include "web/web_server.hpp"
#include "world_options.hpp"

namespace nbv::station {

void register_explore_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<ExploreArguments>();
    CLI::App* cmd = app.add_subcommand(
        "explore", "Explore a simulated world (or, with --devices, the building around the real robot) "
                   "autonomously to Finished and write the session: every depth image with its estimated pose, "
                   "grid.png + grid.yaml, summary.json");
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
        ->check(CLI::Range(0, kMaxScansLimit));
    cmd->add_option("--max-mission-time", args->max_mission_time_min,
                    "Stop after this much mission time, in minutes of the base's clock (driving, turning, "
                    "imaging; default 240): the safety limit")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--ring-images", args->ring_images,
                    "Images per full turn at one place (FastRoomScan's n, and the frontier baseline's "
                    "set; default 3: the 180 deg cone overlaps 60 deg)")
        ->check(CLI::Range(kMinRingImages, kMaxRingImages));
    cmd->add_option("--loop-closing", args->loop_closing, "How a ring's loop is closed: slerp (the paper's, default) or pose-graph")
        ->check(CLI::IsMember({"slerp", "pose-graph"}));
    cmd->add_option("--out", args->out, "The session folder to write (created; see --force). The session is written "
                                        "as the mission goes, in OUT.partial until it ends (see --resume)");
    cmd->add_option("--resume", args->resume,
                    "Go on with the unfinished session SESSION (SESSION.partial: a mission whose process was killed or "
                    "died; or a session stopped by the operator, Ctrl-C or a device fault) from its last checkpoint, with the world (or the robot file's devices), robot, seed and options it was started with, "
                    "to its end; only --web, --web-name, --auto, --exit-when-done and --sim-pace may be given with it");
    cmd->add_flag("--force", args->force, "Replace an existing session in --out (never a folder that holds anything else)");
    cmd->add_option("--web", args->web,
                    "Serve the web station on HOST:PORT (e.g. 127.0.0.1:8080; port 0 picks a free one) and "
                    "wait for the operator's approval before each move; prints the address and the operator "
                    "token (a line 'token: TOKEN')");
    add_web_name_option(*cmd, args->web_names);
    cmd->add_option("--sim-pace", args->sim_pace,
                    "Wall seconds per simulated second of sensing and driving: 0 (default) as fast as the "
                    "computer goes, 1 in real time (a 10 s image takes 10 s, as on the robot: for watching, "
                    "and to rehearse the operator's stop and Ctrl-C, which cut a scan or drive short)")
        ->check(CLI::Range(0.0, 100.0));
    cmd->add_flag("--devices", args->devices,
                  "Explore with the robot file's devices instead of a simulated world: its rosi: section (the "
                  "LMS200 on its rotation unit), base_device: (a base speaking docs/BASE_PROTOCOL.md) and "
                  "camera_device: where it names one (docs/ROBOT.md). The map frame is where the robot stands "
                  "(--start, default 0,0,0); the session holds no truth");
    cmd->add_flag("--ros", args->ros,
                  "Explore with a ROS 1 robot (the master ROS_MASTER_URI names; docs/ROS.md): its RoSi's LaserScan "
                  "lines on scan and turn on joint_states, its base by cmd_vel and odom, at the robot file's speeds. "
                  "The map frame is where the robot stands (--start, default 0,0,0); the session holds no truth");
    cmd->add_option("--ros-base", args->ros_base,
                    "With --ros: how the base is driven. velocity (default): each turn and drive by "
                    "geometry_msgs/Twist on cmd_vel, closed on odom. goals: each motion's end as a "
                    "geometry_msgs/PoseStamped in odom on move_base_simple/goal, for a robot whose navigation stack "
                    "(move_base) drives it, ended by its actionlib status on move_base/status")
        ->check(CLI::IsMember({"velocity", "goals"}));
    cmd->add_option("--ros-rosi-angle", args->ros_rosi_angle,
                    "With --ros: where the RoSi's turn comes from. joint_states (default): the unit's joint "
                    "(rosi_joint) on joint_states, the mounts the robot file's. tf: the laser frame's pose in "
                    "base_link at each line's time, as robot_state_publisher gives it from the robot's URDF, and "
                    "the scanner's and camera's mounts from tf too")
        ->check(CLI::IsMember({"joint_states", "tf"}));
    cmd->add_option("--ros-cloud", args->ros_cloud,
                    "With --ros: the images from whole sweeps (sensor_msgs/PointCloud2, x y z and intensity, from "
                    "an assembler of a rotating or tilting scanner) on this topic instead of the RoSi's lines, about "
                    "the robot file's scanner mount: the first sweep that began after the image was asked for");
    cmd->add_option("--ros-camera-raw", args->ros_camera_raw,
                    "With --ros: the camera's raw pictures (image_raw) on this topic, undistorted here by its "
                    "CameraInfo's distortion (plumb_bob, rational_polynomial or equidistant) into the pinhole of its K, "
                    "instead of the rectified camera/image_rect_color");
    cmd->add_option("--record", args->record,
                    "With --ros: record the session as a ROS bag too (the robot's scan lines, joint states, odometry, "
                    "tf and camera, the grid and events, and each image's lines on nbv/images; `station replay BAG "
                    "--format rosbag` builds the model from it; docs/ROS.md)");
    cmd->add_flag("--auto", args->auto_approve, "With --web: approve every proposal without waiting (watch only)");
    cmd->add_flag("--exit-when-done", args->exit_when_done,
                  "With --web: exit once the session is written instead of serving it until Ctrl-C");
    cmd->callback([&run, args, cmd] {
        run = [args, cmd] {
            if (args->resume.empty() == args->out.empty()) throw InputError("explore: give --out OUT, or --resume SESSION");
            if (args->devices && args->ros) throw InputError("explore: --devices or --ros, not both");
            if (!args->record.empty() && !args->ros) throw InputError("explore: --record records a ROS robot's session: give it with --ros");
            if (args->ros_base != "velocity" && !args->ros) throw InputError("explore: --ros-base drives a ROS robot's base: give it with --ros");
            if (args->ros_rosi_angle != "joint_states" && !args->ros) {
                throw InputError("explore: --ros-rosi-angle reads a ROS robot's RoSi: give it with --ros");
            }
            if (!args->ros_cloud.empty() && !args->ros) throw InputError("explore: --ros-cloud reads a ROS robot's sweeps: give it with --ros");
            if (!args->ros_camera_raw.empty() && !args->ros) {
                throw InputError("explore: --ros-camera-raw reads a ROS robot's camera: give it with --ros");
            }
            if (!args->ros_cloud.empty() && args->ros_rosi_angle != "joint_states") {
                throw InputError("explore: --ros-cloud takes the images from sweeps: not with --ros-rosi-angle");
            }
            if (args->devices || args->ros) {
                const std::string which = args->devices ? "--devices" : "--ros";
                for (const char* name : {"--world", "--up", "--scale", "--add-floor", "--ceiling", "--floor-z", "--seed", "--sim-pace"}) {
                    if (cmd->count(name) > 0) {
                        throw InputError("explore " + which + " explores with a real robot, not a simulated world: " + name +
                                         " cannot be given with it");
                    }
                }
            }
            if (!args->resume.empty()) {
                for (const CLI::Option* o : cmd->get_options()) {
                    const std::string name = o->get_name();
                    if (o->count() > 0 && name != "--resume" && name != "--web" && name != "--web-name" &&
                        name != "--auto" && name != "--exit-when-done" && name != "--sim-pace") {
                        throw InputError("explore --resume goes on with the session's own options; " + name +
                                         " cannot be given with it");
                    }
                }
            }
            return run_explore(*args);
        };
    });
}

}  // namespace nbv::station
