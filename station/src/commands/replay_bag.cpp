#include "commands/replay_bag.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "cli_support.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "robot_options.hpp"
#ifdef NBV_HAVE_ROS
#include "nbv/drivers/ros/ros_cloud_scanner.hpp"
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
    command.add_option("--rosi-angle", options.rosi_angle,
                       "With rosbag: the unit's turn from joint_states (default), or from tf: the laser frame's pose in "
                       "--base-frame from the bag's /tf and /tf_static, which then give the scanner's and camera's mounts too")
        ->check(CLI::IsMember({"joint_states", "tf"}));
    command.add_option("--cloud-topic", options.cloud_topic,
                       "With rosbag: the images from whole sweeps (sensor_msgs/PointCloud2, an assembler's) on this topic "
                       "instead of LaserScan lines, one per sweep taken while the base stood still, about the robot "
                       "file's scanner mount");
    command.add_option("--base-frame", options.base_frame, "With rosbag: the robot's frame in tf (default base_link)");
    command.add_option("--camera-raw", options.camera_raw_topic,
                       "With rosbag: the camera's raw pictures (image_raw) on this topic, undistorted by its CameraInfo, "
                       "instead of the rectified camera/image_rect_color");
}

ReplayInput load_bag(const std::string& bag, const BagReplayOptions& options, const std::string& robot_file) {
#ifdef NBV_HAVE_ROS
    RobotDescription robot = load_robot(robot_file);
    drivers::BagTopics topics;
    topics.scan = options.scan_topic, topics.joint = options.joint_topic, topics.joint_name = options.joint_name;
    topics.odom = options.odom_topic, topics.images = options.images_topic;
    topics.angles_from_tf = options.rosi_angle == "tf", topics.base_frame = options.base_frame, topics.cloud = options.cloud_topic;
    if (!options.cloud_topic.empty() && topics.angles_from_tf) throw InputError("replay: --cloud-topic or --rosi-angle tf, not both");
    if (!options.camera_raw_topic.empty()) topics.camera = options.camera_raw_topic, topics.camera_raw = true;
    const drivers::RosScannerConfig scanner;  // the geometry and mount `explore --ros` takes its images with
    std::vector<drivers::BagImage> images;
    drivers::BagReport report;
    try {
        images = options.cloud_topic.empty()
                     ? drivers::read_bag_images(bag, topics, scanner.geometry, scanner.mount, &report)
                     : drivers::read_bag_sweeps(bag, topics, drivers::RosCloudScannerConfig{}.geometry, robot.T_robot_scanner, &report);
    } catch (const drivers::BagError& e) {
        throw InputError(e.what());
    }
    const auto pictures = std::count_if(images.begin(), images.end(), [](const drivers::BagImage& i) { return !i.picture.empty(); });
    if (!options.cloud_topic.empty()) {
        spdlog::info("{}: {} images ({} coloured by the camera) from {} sweeps on {}, {} odometry reports", bag, images.size(),
                     pictures, report.sweeps, options.cloud_topic, report.odometry);
    } else {
        spdlog::info("{}: {} images ({} coloured by the camera) from {} lines ({} refused), {}, {} odometry reports{}", bag,
                     images.size(), pictures, report.lines, report.lines_refused,
                     !topics.angles_from_tf ? std::to_string(report.joint_states) + " joint states"
                     : report.tilting      ? std::string("the angles from tf (a tilting unit)")
                                           : std::string("the angles from tf"),
                     report.odometry,
                     report.from_markers ? "; the images' lines as nbv/images marked them"
                     : report.tilting    ? "; a stroke at each stop"
                                         : "; a half turn at each stop");
    }
    if (report.camera) robot.camera = *report.camera;  // its pictures colour the images as in the mission
    if (report.scanner_mount) robot.T_robot_scanner = *report.scanner_mount;
    if (report.camera_mount) robot.T_scanner_camera = *report.camera_mount;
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
