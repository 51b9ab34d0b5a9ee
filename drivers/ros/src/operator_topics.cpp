#include "nbv/drivers/ros/operator_topics.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <std_msgs/Empty.h>
#include <std_msgs/Int32.h>
#include <std_msgs/String.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "ros_conversions.hpp"

namespace nbv::drivers {
namespace {

std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) >= 0x20) out += c;
    }
    return out + "\"";
}

}  // namespace

struct OperatorTopics::Ros {
    ros::Publisher answers;
    std::vector<ros::Subscriber> subscribers;
};

OperatorTopics::OperatorTopics(std::shared_ptr<RosNode> node, OperatorCommands commands)
    : node_(std::move(node)), commands_(std::move(commands)), ros_(std::make_unique<Ros>()) {
    ros::NodeHandle& nh = node_->handle();
    ros_->answers = nh.advertise<std_msgs::String>("operator/answers", 20);
    const auto answer = [this](const std::string& action, const OperatorAnswer& a) {
        std_msgs::String m;
        std::ostringstream j;
        j << "{\"action\": " << quoted(action) << ", \"status\": " << a.status << ", \"message\": " << quoted(a.message) << "}";
        m.data = j.str();
        ros_->answers.publish(m);
    };
    const auto simple = [&](const std::string& action, std::function<OperatorAnswer()> OperatorCommands::*which) {
        ros_->subscribers.push_back(nh.subscribe<std_msgs::Empty>("operator/" + action, 5, [this, action, which, answer](const std_msgs::Empty::ConstPtr&) {
            answer(action, (commands_.*which)());
        }));
    };
    simple("approve", &OperatorCommands::approve);
    simple("pause", &OperatorCommands::pause);
    simple("resume", &OperatorCommands::resume);
    simple("stop", &OperatorCommands::stop);
    ros_->subscribers.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        "operator/override", 5, [this, answer](const geometry_msgs::PoseStamped::ConstPtr& m) {
            const Pose2 goal{m->pose.position.x, m->pose.position.y, yaw_of(m->pose.orientation)};
            if (!m->header.frame_id.empty() && m->header.frame_id != "map" && m->header.frame_id != "/map") {
                return answer("override", {422, "the goal must be in frame map, not '" + m->header.frame_id + "'"});
            }
            if (!goal.translation().allFinite() || !std::isfinite(goal.yaw_rad)) {
                return answer("override", {422, "the goal is not finite"});
            }
            answer("override", commands_.override_view(goal));
        }));
    for (const bool approve : {true, false}) {
        const std::string action = approve ? "door_approve" : "door_refuse";
        ros_->subscribers.push_back(nh.subscribe<std_msgs::Int32>("operator/" + action, 5, [this, action, approve, answer](const std_msgs::Int32::ConstPtr& m) {
            answer(action, commands_.decide_door(m->data, approve));
        }));
    }
}

OperatorTopics::~OperatorTopics() = default;

}  // namespace nbv::drivers
