#include "commands/replay_bag.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "cli_support.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "robot_options.hpp"
#ifdef NBV_HAVE_ROS
#include "nbv/drivers/ros/session_bag.hpp"
#endif

namespace nbv::station {

void add_bag_replay_options(CLI::App& command, BagReplayOptions& options) {
    command.add_option("--scan-topic", options.scan_topic, "With rosbag: the scanner's sensor_msgs/LaserScan lines (default scan)");
    command.add_option("--joint-topic", options.joint_topic, "With rosbag: the rotation unit's sensor_msgs/JointState (default joint_states)");
    command.add_option("--joint-name", options.joint_name, "With rosbag: the rotation joint's name in it (default rosi_joint)");
    command.add_option("--images-topic", options.images_topic,
                       "With rosbag: the images' markers `explore --ros --record` writes (default nbv/images); in a bag "
                       "without them (or naming a topic it lacks) each half turn of the unit while the base stood still is an image");
    command.add_option("--odom-topic", options.odom_topic,
                       "With rosbag: nav_msgs/Odometry, the images' initial poses and where the base stood still (default odom)");
}

ReplayInput load_bag(const std::string& bag, const BagReplayOptions& options, const std::string& robot_file) {
#ifdef NBV_HAVE_ROS
    RobotDescription robot = load_robot(robot_file);
    drivers::BagTopics topics;
    topics.scan = options.scan_topic, topics.joint = options.joint_topic, topics.joint_name = options.joint_name;
    topics.odom = options.odom_topic, topics.images = options.images_topic;
    const drivers::RosScannerConfig scanner;  // the geometry and mount `explore --ros` takes its images with
    std::vector<drivers::BagImage> images;
    drivers::BagReport report;
    try {
        images = drivers::read_bag_images(bag, topics, scanner.geometry, scanner.mount, &report);
    } catch (const drivers::BagError& e) {
        throw InputError(e.what());
    }
    const auto pictures = std::count_if(images.begin(), images.end(), [](const drivers::BagImage& i) { return !i.picture.empty(); });
    spdlog::info("{}: {} images ({} coloured by the camera) from {} lines ({} refused), {} joint states, {} odometry reports{}",
                 bag, images.size(), pictures, report.lines, report.lines_refused, report.joint_states, report.odometry,
                 report.from_markers ? "; the images' lines as nbv/images marked them" : "; a half turn at each stop");
    if (report.camera) robot.camera = *report.camera;  // its pictures colour the images as in the mission
    const MissionParams mission;  // the acquisition as a mission's
    ReplayInput in;
    for (drivers::BagImage& image : images) {
        ProcessedScan scan = process_depth_image(std::move(image.image), image.picture, robot, mission.acquisition);
        in.clouds.push_back(surfels_from_mesh(scan.mesh));
        in.meshes.push_back(std::move(scan.mesh));
        in.names.push_back(image.name);
        if (image.odometry) in.initial.push_back(image.odometry->to_isometry(0.0) * robot.T_robot_scanner);
        else in.initial.push_back(std::nullopt);
    }
    return in;
#else
    (void)bag, (void)options, (void)robot_file;
    throw InputError("--format rosbag: this station was built without ROS 1 (roscpp not found; scripts/setup.sh installs it)");
#endif
}

}  // namespace nbv::station
