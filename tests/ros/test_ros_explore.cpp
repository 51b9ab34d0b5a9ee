// `station explore --ros`: a mission on a ROS robot, here `station sim-robot --ros` (another
// process) on this test's master: the images come from its RoSi's LaserScan lines and its turn
// and mounts in tf (by joint_states in test_ros_mission.cpp), the motions go as navigation goals (move_base_simple/goal, move_base/status), as on a robot that
// runs move_base (by cmd_vel and odom in test_ros_mission.cpp). The session holds no truth; the robot's true pose, which it
// publishes on `truth` for evaluation, is what the images' poses are checked against. The mission
// shows itself on ROS: the model, the grid, the markers and its events.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <geometry_msgs/PoseStamped.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/ros/ros_node.hpp"
#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/exploration/localizer.hpp"
#include "nbv/engine/math/pose2.hpp"
#include "nbv/engine/robot_description.hpp"
#include "ros_master.hpp"
#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

namespace fs = std::filesystem;

double yaw_of(const geometry_msgs::Quaternion& q) {
    return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

/// The truth, as the simulated robot publishes it for evaluation: ROS time (the wall clock
/// here) and pose.
struct TruthListener {
    std::mutex mutex;
    std::vector<std::pair<double, Pose2>> truth;
    ros::Subscriber sub;

    explicit TruthListener(ros::NodeHandle& nh) {
        sub = nh.subscribe<nav_msgs::Odometry>("truth", 100, [this](const nav_msgs::Odometry::ConstPtr& m) {
            const std::lock_guard<std::mutex> lock(mutex);
            truth.push_back({m->header.stamp.toSec(), {m->pose.pose.position.x, m->pose.pose.position.y, yaw_of(m->pose.pose.orientation)}});
        });
    }

    /// The worst distance and heading error (m, deg) of the session's images from where the robot
    /// truly stood when each was written (it stands still from the image to its file; the truth's
    /// stamps and the files' times are the same clock); every image must be registered.
    std::pair<double, double> worst_image_error(const fs::path& session, std::size_t images) {
        const nlohmann::json poses = nlohmann::json::parse(std::ifstream(session / "poses.json"));
        EXPECT_EQ(poses["scans"].size(), images);
        double worst_m = 0.0, worst_deg = 0.0;
        for (const nlohmann::json& scan : poses["scans"]) {
            EXPECT_TRUE(scan["registered"].get<bool>()) << scan.dump();
            Eigen::Matrix4d T;
            for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = scan["T_map_scan"].at(i).get<double>();
            const Pose2 estimate = robot_pose_from_scan(Eigen::Isometry3d(T), RobotDescription{});
            struct stat file {};
            EXPECT_EQ(stat((session / "images" / (scan["name"].get<std::string>() + ".ply")).c_str(), &file), 0);
            const double t = static_cast<double>(file.st_mtim.tv_sec) + 1e-9 * static_cast<double>(file.st_mtim.tv_nsec);
            Pose2 at;
            {
                const std::lock_guard<std::mutex> lock(mutex);
                EXPECT_FALSE(truth.empty());
                for (const auto& [stamp, pose] : truth) {
                    if (stamp <= t) at = pose;
                }
            }
            worst_m = std::max(worst_m, (estimate.translation() - at.translation()).norm());
            worst_deg = std::max(worst_deg, std::abs(rad_to_deg(wrap_angle(estimate.yaw_rad - at.yaw_rad))));
        }
        return {worst_m, worst_deg};
    }
};

TEST(StationRos, ExploresTheSimulatedRosRobotByNavigationGoals) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-explore"), session = dir / "session";
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,0"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    const std::shared_ptr<drivers::RosNode> node = drivers::RosNode::start("nbv_tests");
    TruthListener truth(node->handle());
    std::atomic<std::size_t> goals{0};
    ros::Subscriber goal_sub = node->handle().subscribe<geometry_msgs::PoseStamped>(
        "move_base_simple/goal", 100, [&](const geometry_msgs::PoseStamped::ConstPtr&) { ++goals; });
    std::mutex mutex;

    // What the mission shows.
    std::size_t model_points = 0, markers = 0;
    std::vector<std::string> events;
    int free_cells = 0, obstacle_cells = 0, wall_cells = 0, ground_cells = 0;
    ros::Subscriber model_sub = node->handle().subscribe<sensor_msgs::PointCloud2>("model", 1, [&](const sensor_msgs::PointCloud2::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(mutex);
        model_points = static_cast<std::size_t>(m->width) * m->height;
    });
    ros::Subscriber grid_sub = node->handle().subscribe<nav_msgs::OccupancyGrid>("grid", 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(mutex);
        free_cells = static_cast<int>(std::count(m->data.begin(), m->data.end(), 0));
        obstacle_cells = static_cast<int>(std::count(m->data.begin(), m->data.end(), 100));
    });
    // One grid per attribute as well.
    ros::Subscriber wall_sub = node->handle().subscribe<nav_msgs::OccupancyGrid>("grid/wall", 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(mutex);
        wall_cells = static_cast<int>(std::count(m->data.begin(), m->data.end(), 100));
    });
    ros::Subscriber ground_sub = node->handle().subscribe<nav_msgs::OccupancyGrid>("grid/ground", 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(mutex);
        ground_cells = static_cast<int>(std::count(m->data.begin(), m->data.end(), 100));
    });
    // And the cells' heights (the walls 2.6 m high, the floor at 0).
    std::size_t height_cells = 0;
    float lowest_m = 1e9f, highest_m = -1e9f, floor_spread_m = 0.0f;  // z - max_height_m: the floor's z, one value
    ros::Subscriber heights_sub = node->handle().subscribe<sensor_msgs::PointCloud2>("grid/heights", 1, [&](const sensor_msgs::PointCloud2::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(mutex);
        height_cells = static_cast<std::size_t>(m->width) * m->height;
        lowest_m = 1e9f, highest_m = -1e9f, floor_spread_m = 0.0f;
        sensor_msgs::PointCloud2ConstIterator<float> z(*m, "z"), lo(*m, "min_height_m"), hi(*m, "max_height_m");
        const float floor_z_m = height_cells > 0 ? *z - *hi : 0.0f;
        for (std::size_t i = 0; i < height_cells; ++i, ++z, ++lo, ++hi) {
            lowest_m = std::min(lowest_m, *lo), highest_m = std::max(highest_m, *hi);
            floor_spread_m = std::max(floor_spread_m, std::abs(*z - *hi - floor_z_m));
        }
    });
    ros::Subscriber marker_sub = node->handle().subscribe<visualization_msgs::MarkerArray>(
        "mission_markers", 1, [&](const visualization_msgs::MarkerArray::ConstPtr& m) {
            const std::lock_guard<std::mutex> lock(mutex);
            markers = m->markers.size();
        });
    ros::Subscriber event_sub = node->handle().subscribe<std_msgs::String>("mission_events", 100, [&](const std_msgs::String::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(mutex);
        events.push_back(m->data);
    });

    const testing::CliRun run =
        testing::station("explore --ros --ros-base goals --ros-rosi-angle tf --start 2,2,0 --max-scans 6 --out " + session.string());
    ASSERT_EQ(run.exit_code, 3) << run.output << testing::read_file(dir / "sim-robot.log");  // the image limit
    EXPECT_NE(run.output.find("on the ROS robot"), std::string::npos) << run.output;
    EXPECT_FALSE(fs::exists(session / "truth.json"));
    std::ifstream journal(session / "journal.jsonl");
    std::string begin;
    std::getline(journal, begin);
    EXPECT_EQ(nlohmann::json::parse(begin)["options"]["ros"]["base"], "goals") << begin;
    EXPECT_EQ(nlohmann::json::parse(begin)["options"]["ros"]["rosi_angle"], "tf") << begin;
    EXPECT_NE(run.output.find("the scanner's mount from tf"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("the camera's mount from tf (camera)"), std::string::npos) << run.output;

    // Every image registered where the robot truly stood, the door crossed by goals.
    const auto [worst_m, worst_deg] = truth.worst_image_error(session, 6);
    const double path_m = nlohmann::json::parse(std::ifstream(session / "summary.json"))["path_length_m"].get<double>();
    std::printf("explored over ROS by %zu goals: 6 images, %.1f m, the worst %.1f cm / %.2f deg from the robot's true pose\n",
                goals.load(), path_m, 100 * worst_m, worst_deg);
    EXPECT_GT(path_m, 3.0);  // through the door at x = 5
    EXPECT_GT(goals.load(), 6u);
    EXPECT_LT(worst_m, 0.05);
    EXPECT_LT(worst_deg, 1.0);

    const std::lock_guard<std::mutex> lock(mutex);
    std::printf("shown on ROS: a model of %zu points, a grid of %d free and %d obstacle cells, %zu markers, %zu events\n",
                model_points, free_cells, obstacle_cells, markers, events.size());
    EXPECT_GT(model_points, 10000u);
    EXPECT_GT(free_cells, 1000);
    EXPECT_GT(obstacle_cells, 100);
    std::printf("and per attribute: %d wall cells, %d ground cells\n", wall_cells, ground_cells);
    EXPECT_GT(wall_cells, 100);
    EXPECT_GT(ground_cells, 1000);
    std::printf("and the heights of %zu cells: %.2f to %.2f m above the floor\n", height_cells, lowest_m, highest_m);
    EXPECT_GT(height_cells, static_cast<std::size_t>(ground_cells));
    EXPECT_NEAR(lowest_m, 0.0, 0.05);
    EXPECT_NEAR(highest_m, 2.6, 0.1);
    EXPECT_LT(floor_spread_m, 1e-4);
    EXPECT_GE(markers, 3u);  // the clearing, the proposal's goal and path, the doors, the robot's path
    ASSERT_FALSE(events.empty());
    EXPECT_TRUE(std::any_of(events.begin(), events.end(), [](const std::string& e) {
        return nlohmann::json::parse(e)["event"] == "proposal";
    })) << events.front();
}

// The mission on an assembler's sweeps (PointCloud2) instead of the RoSi's lines: a ring of
// three images, each registered where the robot truly stood.
TEST(StationRos, ExploresOnAnAssemblersSweeps) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-explore-cloud"), session = dir / "session";
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,0"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    const std::shared_ptr<drivers::RosNode> node = drivers::RosNode::start("nbv_tests");
    TruthListener truth(node->handle());
    const testing::CliRun run = testing::station("explore --ros --ros-cloud cloud --start 2,2,0 --max-scans 3 --out " + session.string());
    ASSERT_EQ(run.exit_code, 3) << run.output << testing::read_file(dir / "sim-robot.log");  // the image limit
    EXPECT_NE(run.output.find("the scanner's sweeps on cloud"), std::string::npos) << run.output;
    std::ifstream journal(session / "journal.jsonl");
    std::string begin;
    std::getline(journal, begin);
    EXPECT_EQ(nlohmann::json::parse(begin)["options"]["ros"]["cloud"], "cloud") << begin;
    const auto [worst_m, worst_deg] = truth.worst_image_error(session, 3);
    std::printf("explored over ROS on sweeps: 3 images, the worst %.1f cm / %.2f deg from the robot's true pose\n", 100 * worst_m,
                worst_deg);
    EXPECT_LT(worst_m, 0.05);
    EXPECT_LT(worst_deg, 1.0);
}

// The mission on a tilting unit's lines (a level plane nodding about the scanner's right axis,
// its turn in tf): told from a RoSi by tf, each image one stroke; a ring of three images, each
// registered where the robot truly stood.
TEST(StationRos, ExploresOnANoddingUnitsLines) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-explore-nodding"), session = dir / "session";
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,0",
                                   "--unit", "nodding"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    const std::shared_ptr<drivers::RosNode> node = drivers::RosNode::start("nbv_tests");
    TruthListener truth(node->handle());
    const testing::CliRun run =
        testing::station("explore --ros --ros-rosi-angle tf --start 2,2,0 --max-scans 3 --out " + session.string());
    ASSERT_EQ(run.exit_code, 3) << run.output << testing::read_file(dir / "sim-robot.log");  // the image limit
    EXPECT_NE(run.output.find("a tilting unit"), std::string::npos) << run.output;
    const auto [worst_m, worst_deg] = truth.worst_image_error(session, 3);
    std::printf("explored over ROS on a nodding unit: 3 images, the worst %.1f cm / %.2f deg from the robot's true pose\n",
                100 * worst_m, worst_deg);
    EXPECT_LT(worst_m, 0.05);
    EXPECT_LT(worst_deg, 1.0);
}

// Without a robot file, the robot's body comes from its URDF on the master (robot_description):
// the simulated robot is the paper's 0.8 m platform, and the session's robot is that platform.
TEST(StationRos, WithoutARobotFileTheBodyComesFromRobotDescription) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-explore-urdf"), session = dir / "session";
    const std::string rosete = (fs::path(NBV_ASSETS_DIR_FOR_TESTS) / "robots" / "rosete-0.8m.yaml").string();
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,0",
                                   "--robot", rosete},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    const testing::CliRun run =
        testing::station("explore --ros --ros-rosi-angle tf --start 2,2,0 --max-scans 1 --out " + session.string());
    ASSERT_EQ(run.exit_code, 3) << run.output << testing::read_file(dir / "sim-robot.log");  // the image limit
    EXPECT_NE(run.output.find("the robot 'rosete-0.8m' from robot_description: footprint radius 0.400 m"), std::string::npos)
        << run.output;
    const RobotDescription taken = drivers::read_robot_file(session / "robot.yaml");
    const RobotDescription expected = testing::rosete_robot();
    EXPECT_EQ(taken.name, "rosete-0.8m");
    EXPECT_NEAR(taken.footprint_radius_m, expected.footprint_radius_m, 1e-4);
    EXPECT_NEAR(taken.height_m, expected.height_m, 1e-4);
    EXPECT_EQ(taken.body_robot.size(), expected.body_robot.size());
}

TEST(StationRos, WithoutAMasterTheExplorationSaysSoAndLeavesNothing) {
    const fs::path dir = testing::temp_dir("ros-explore-no-master");
    const testing::CliRun run = testing::station("explore --ros --out " + (dir / "s").string(), true,
                                                 "ROS_MASTER_URI=http://127.0.0.1:9 ROS_HOME=" + dir.string());
    EXPECT_EQ(run.exit_code, 1) << run.output;
    EXPECT_NE(run.output.find("no master answers at http://127.0.0.1:9"), std::string::npos) << run.output;
    EXPECT_FALSE(fs::exists(dir / "s.partial"));
    const testing::CliRun both = testing::station("explore --ros --devices --out " + (dir / "t").string());
    EXPECT_EQ(both.exit_code, 2);
    EXPECT_NE(both.output.find("--devices or --ros, not both"), std::string::npos) << both.output;
}

TEST(StationRos, TheOperatorsCommandsComeFromTopicsToo) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-operator"), session = dir / "session";
    const fs::path images = session.string() + ".partial/images";
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,0"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    const std::shared_ptr<drivers::RosNode> node = drivers::RosNode::start("nbv_tests");
    std::mutex mutex;
    std::vector<nlohmann::json> answers;
    ros::Subscriber sub = node->handle().subscribe<std_msgs::String>("operator/answers", 50, [&](const std_msgs::String::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(mutex);
        answers.push_back(nlohmann::json::parse(m->data));
    });
    ros::Publisher approve = node->handle().advertise<std_msgs::Empty>("operator/approve", 5);
    ros::Publisher stop = node->handle().advertise<std_msgs::Empty>("operator/stop", 5);
    ros::Publisher override_view = node->handle().advertise<geometry_msgs::PoseStamped>("operator/override", 5);
    // Supervised on the web page, and from the topics.
    testing::StationProcess station({"explore", "--ros", "--start", "2,2,0", "--web", "127.0.0.1:0", "--exit-when-done",
                                     "--out", session.string()},
                                    dir / "explore.log");
    ASSERT_TRUE(station.started());
    const auto answered = [&](const std::string& action, int status) {
        const std::lock_guard<std::mutex> lock(mutex);
        return std::count_if(answers.begin(), answers.end(), [&](const nlohmann::json& a) {
            return a["action"] == action && a["status"] == status;
        });
    };
    // Connected both ways first: a message published before ROS has joined a publisher to its
    // subscriber is lost.
    for (int i = 0; i < 600 && (sub.getNumPublishers() == 0 || approve.getNumSubscribers() == 0 ||
                                override_view.getNumSubscribers() == 0 || stop.getNumSubscribers() == 0); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ASSERT_GT(sub.getNumPublishers(), 0u) << testing::read_file(dir / "explore.log");
    // One command at a time, each until it is done (409 while nothing waits for it).
    const auto until_done = [&](const std::string& action, const auto& send) {
        for (int i = 0; i < 100; ++i) {
            std::size_t seen;
            {
                const std::lock_guard<std::mutex> lock(mutex);
                seen = answers.size();
            }
            send();
            for (int k = 0; k < 100; ++k) {  // its answer
                {
                    const std::lock_guard<std::mutex> lock(mutex);
                    if (answers.size() > seen) break;
                }
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
            if (answered(action, 200) > 0) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(300));
        }
        return false;
    };
    EXPECT_TRUE(until_done("approve", [&] { approve.publish(std_msgs::Empty()); }));
    for (int i = 0; i < 300 && !fs::exists(images / "scan000.ply"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_TRUE(fs::exists(images / "scan000.ply")) << testing::read_file(dir / "explore.log");
    // The next view where the operator says: 1 m on, facing +y.
    geometry_msgs::PoseStamped goal;
    goal.header.frame_id = "map";
    goal.pose.position.x = 3.0, goal.pose.position.y = 2.0;
    goal.pose.orientation.z = std::sin(0.25 * M_PI), goal.pose.orientation.w = std::cos(0.25 * M_PI);
    EXPECT_TRUE(until_done("override", [&] { override_view.publish(goal); })) << testing::read_file(dir / "explore.log");
    EXPECT_EQ(answered("approve", 200), 1);  // none of the approvals went to the overridden proposal
    for (int i = 0; i < 300 && !fs::exists(images / "scan001.ply"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_TRUE(fs::exists(images / "scan001.ply")) << testing::read_file(dir / "explore.log");
    EXPECT_TRUE(until_done("stop", [&] { stop.publish(std_msgs::Empty()); }));
    station.wait_exit(60.0);
    // The image after the override stands where the operator put it.
    const nlohmann::json poses = nlohmann::json::parse(std::ifstream(session / "poses.json"));
    ASSERT_GE(poses["scans"].size(), 2u);
    Eigen::Matrix4d T;
    for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = poses["scans"][1]["T_map_scan"].at(i).get<double>();
    const Pose2 second = robot_pose_from_scan(Eigen::Isometry3d(T), RobotDescription{});
    std::printf("operator over ROS: the overridden view's image at (%.3f, %.3f, %.1f deg)\n", second.x_m, second.y_m,
                rad_to_deg(second.yaw_rad));
    EXPECT_NEAR(second.x_m, 3.0, 0.05);
    EXPECT_NEAR(second.y_m, 2.0, 0.05);
    EXPECT_NEAR(rad_to_deg(second.yaw_rad), 90.0, 2.0);
    const nlohmann::json summary = nlohmann::json::parse(std::ifstream(session / "summary.json"));
    EXPECT_EQ(summary["end"], "stopped");
}

TEST(StationRos, TheRvizConfigShowsWhatTheMissionPublishes) {
    const std::string rviz = testing::read_file(fs::path(NBV_ASSETS_DIR_FOR_TESTS) / "rviz" / "nbv_station.rviz");
    for (const char* shown :
         {"Topic: /model", "Topic: /grid", "Topic: /grid/heights", "Marker Topic: /mission_markers", "Fixed Frame: map"}) {
        EXPECT_NE(rviz.find(shown), std::string::npos) << shown;
    }
}

}  // namespace
}  // namespace nbv
