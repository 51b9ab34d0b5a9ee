// The ROS 1 bridge's base: RosBase drives `station sim-robot --ros` (another process, on a master
// of this test's) by cmd_vel, closed on its odom: turns and drives end where the odometry says,
// a wall stops a drive and it is reported blocked, the e-stop refuses motions while it holds,
// and a robot whose odometry stops coming is lost. The same by navigation goals
// (move_base_simple/goal, move_base/status), as on a robot that runs move_base.
#include <gtest/gtest.h>
#include <actionlib_msgs/GoalStatusArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include <cmath>
#include <mutex>
#include <thread>

#include "nbv/drivers/ros/ros_base.hpp"
#include "nbv/engine/math/angles.hpp"
#include "ros_master.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

namespace fs = std::filesystem;

/// Waits up to `s` for `done()`.
template <typename Done>
bool within(double s, Done done) {
    for (const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(s);
         std::chrono::steady_clock::now() < until;) {
        if (done()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return done();
}

TEST(RosBase, DrivesTheSimulatedRosRobotByItsOdometry) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-base");
    // Its topics remapped as a robot's often are, into a namespace of their own.
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,0", "--remap",
                                   "cmd_vel:=robot/cmd_vel", "--remap", "odom:=robot/odom"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    const std::shared_ptr<drivers::RosNode> node = drivers::RosNode::start("nbv_tests");
    drivers::RosBaseConfig config;
    config.start = {2.0, 2.0, 0.0};
    config.cmd_vel_topic = "robot/cmd_vel", config.odom_topic = "robot/odom";
    drivers::RosBase base(node, config);
    ASSERT_TRUE(within(20.0, [&] { return base.reported().has_value(); })) << testing::read_file(dir / "sim-robot.log");
    ros::Publisher e_stop = node->handle().advertise<std_msgs::Bool>("e_stop", 1, /*latch=*/true);

    // A quarter turn to the left, then 1 m: to (2, 3) facing +y.
    MotionResult r = base.rotate(deg_to_rad(90.0));
    EXPECT_TRUE(r.completed) << r.reason;
    EXPECT_NEAR(rad_to_deg(base.odometry().yaw_rad), 90.0, 0.5);
    r = base.translate(1.0);
    EXPECT_TRUE(r.completed) << r.reason;
    EXPECT_NEAR(r.moved_m, 1.0, 0.005);
    const Pose2 at = base.odometry();
    EXPECT_NEAR(at.x_m, 2.0, 0.05);
    EXPECT_NEAR(at.y_m, 3.0, 0.05);
    std::printf("ROS base: turned to %.2f deg, drove %.4f m in %.2f s\n", rad_to_deg(at.yaw_rad), r.moved_m, r.duration_s);

    // The room's wall at y = 4: a 3 m drive stops at the footprint's 0.275 m before it, blocked.
    r = base.translate(3.0);
    EXPECT_FALSE(r.completed);
    EXPECT_EQ(r.status, DeviceStatus::Ok) << r.reason;
    EXPECT_NEAR(r.blocked_after_m, 0.725, 0.06) << r.reason;
    EXPECT_NE(r.reason.find("stopped moving"), std::string::npos) << r.reason;

    // The e-stop refuses a motion while it holds; released, the motion goes.
    std_msgs::Bool on;
    on.data = true;
    e_stop.publish(on);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    r = base.translate(-0.5);
    EXPECT_FALSE(r.completed);
    EXPECT_NE(r.reason.find("e-stop"), std::string::npos) << r.reason;
    on.data = false;
    e_stop.publish(on);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    r = base.translate(-0.5);
    EXPECT_TRUE(r.completed) << r.reason;

    // The robot's process gone: its odometry stops, the next motion finds the base lost.
    EXPECT_EQ(robot.stop(), 0);  // SIGINT: a clean end
    std::this_thread::sleep_for(std::chrono::milliseconds(1200));
    r = base.rotate(0.5);
    EXPECT_EQ(r.status, DeviceStatus::DeviceLost) << r.reason;
    EXPECT_NE(r.reason.find("no odometry on robot/odom"), std::string::npos) << r.reason;
}

/// `station sim-robot --ros` in the two rooms at (2, 2, 0), and a RosBase that drives it by
/// navigation goals in `goal_frame`, once its odometry came.
struct GoalDrivenRobot {
    fs::path dir;
    bool master = (testing::ros_master(), true);  // before the robot's process
    testing::StationProcess robot;
    std::shared_ptr<drivers::RosNode> node;
    std::unique_ptr<drivers::RosBase> base;

    GoalDrivenRobot(const std::string& name, const std::string& goal_frame)
        : dir(testing::temp_dir(name)),
          robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,0"}, dir / "sim-robot.log") {
        if (!robot.started()) return;
        node = drivers::RosNode::start("nbv_tests");
        drivers::RosBaseConfig config;
        config.start = {2.0, 2.0, 0.0};
        config.control = drivers::RosBaseControl::Goals;
        config.goal_frame = goal_frame;
        base = std::make_unique<drivers::RosBase>(node, config);
        if (!within(20.0, [&] { return base->reported().has_value(); })) base.reset();
    }
};

TEST(RosBase, DrivesTheSimulatedRosRobotByNavigationGoals) {
    GoalDrivenRobot rig("ros-base-goals", "odom");
    ASSERT_TRUE(rig.base) << testing::read_file(rig.dir / "sim-robot.log");
    drivers::RosBase& base = *rig.base;
    const std::shared_ptr<drivers::RosNode>& node = rig.node;
    std::mutex mutex;
    std::vector<actionlib_msgs::GoalStatus> ended;  // each goal's last status, in the order they ended
    ros::Subscriber status = node->handle().subscribe<actionlib_msgs::GoalStatusArray>(
        "move_base/status", 10, [&](const actionlib_msgs::GoalStatusArray::ConstPtr& m) {
            const std::lock_guard<std::mutex> lock(mutex);
            for (const auto& s : m->status_list) {
                if (s.status == actionlib_msgs::GoalStatus::ACTIVE) continue;
                if (ended.empty() || ended.back().goal_id.id != s.goal_id.id) ended.push_back(s);
            }
        });

    // Three quarter turns to the left as two goals, then 1 m: to (2, 3) facing +y.
    MotionResult r = base.rotate(deg_to_rad(-270.0));
    EXPECT_TRUE(r.completed) << r.reason;
    EXPECT_NEAR(rad_to_deg(wrap_angle(base.odometry().yaw_rad)), 90.0, 0.5);
    r = base.translate(1.0);
    EXPECT_TRUE(r.completed) << r.reason;
    EXPECT_NEAR(r.moved_m, 1.0, 0.01);
    const Pose2 at = base.odometry();
    EXPECT_NEAR(at.x_m, 2.0, 0.05);
    EXPECT_NEAR(at.y_m, 3.0, 0.05);
    // Back half a metre: a goal behind, driven backwards.
    r = base.translate(-0.5);
    EXPECT_TRUE(r.completed) << r.reason;
    EXPECT_NEAR(r.moved_m, -0.5, 0.01);
    std::printf("ROS base by goals: at %.3f, %.3f, %.2f deg\n", base.odometry().x_m, base.odometry().y_m,
                rad_to_deg(base.odometry().yaw_rad));

    // The room's wall at y = 4: the robot stops at its footprint's 0.275 m before it, the goal aborted.
    r = base.translate(3.0);
    EXPECT_FALSE(r.completed);
    EXPECT_EQ(r.status, DeviceStatus::Ok) << r.reason;
    EXPECT_NEAR(r.blocked_after_m, 1.225, 0.06) << r.reason;
    EXPECT_NE(r.reason.find("gave up on the goal: blocked"), std::string::npos) << r.reason;

    // The e-stop during a goal cancels it.
    ros::Publisher e_stop = node->handle().advertise<std_msgs::Bool>("e_stop", 1, /*latch=*/true);
    std::thread press([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(800));
        std_msgs::Bool on;
        on.data = true;
        e_stop.publish(on);
    });
    r = base.rotate(deg_to_rad(120.0));
    press.join();
    EXPECT_FALSE(r.completed);
    EXPECT_NE(r.reason.find("e-stop"), std::string::npos) << r.reason;
    ASSERT_TRUE(within(2.0, [&] {
        const std::lock_guard<std::mutex> lock(mutex);
        return !ended.empty() && ended.back().status == actionlib_msgs::GoalStatus::PREEMPTED;
    }));
    const std::lock_guard<std::mutex> lock(mutex);
    std::vector<int> statuses;
    for (const auto& s : ended) statuses.push_back(s.status);
    EXPECT_EQ(statuses, (std::vector<int>{3, 3, 3, 3, 4, 2}));  // succeeded x4, aborted, preempted
}

TEST(RosBase, TheSimulatedRobotRejectsAGoalInAFrameItDoesNotKnow) {
    GoalDrivenRobot rig("ros-base-frame", "map");
    ASSERT_TRUE(rig.base) << testing::read_file(rig.dir / "sim-robot.log");
    const MotionResult r = rig.base->translate(0.5);
    EXPECT_FALSE(r.completed);
    EXPECT_NE(r.reason.find("goal in frame 'map': this robot takes goals in 'odom'"), std::string::npos) << r.reason;
    EXPECT_NEAR(r.moved_m, 0.0, 0.005);
}

TEST(RosBase, BadConfigurationsAreRefusedByName) {
    drivers::RosBaseConfig c;
    c.min_speed_mps = 2.0;
    EXPECT_THROW(c.validate(), std::invalid_argument);
    c = {};
    c.odom_topic.clear();
    try {
        c.validate();
        FAIL() << "accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("odom_topic"), std::string::npos) << e.what();
    }
    c = {};
    c.control = drivers::RosBaseControl::Goals;
    c.goal_frame.clear();
    EXPECT_THROW(c.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
