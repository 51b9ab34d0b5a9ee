#pragma once
// The operator's commands from ROS topics, for scripts and RViz, beside the web station's page:
// `operator/approve`, `operator/pause`, `operator/resume`, `operator/stop` (std_msgs/Empty),
// `operator/override` (geometry_msgs/PoseStamped in frame map: the next view there instead; RViz's
// "2D Nav Goal" tool in assets/rviz/nbv_station.rviz sends it), `operator/door_approve` and
// `operator/door_refuse` (std_msgs/Int32: the door's index). Each command's answer, as the web
// station's, goes to `operator/answers` (std_msgs/String, JSON {"action", "status", "message"}).
// Plain callbacks: the station wires them to its operator loop.
#include <functional>
#include <memory>
#include <string>

#include "nbv/drivers/ros/ros_node.hpp"
#include "nbv/engine/math/pose2.hpp"

namespace nbv::drivers {

struct OperatorAnswer {
    int status = 200;  ///< as the web station's: 200 done, 409 not now, 422 refused
    std::string message;
};

struct OperatorCommands {
    std::function<OperatorAnswer()> approve, pause, resume, stop;
    std::function<OperatorAnswer(const Pose2&)> override_view;
    std::function<OperatorAnswer(int, bool)> decide_door;
};

class OperatorTopics {
public:
    OperatorTopics(std::shared_ptr<RosNode> node, OperatorCommands commands);
    ~OperatorTopics();
    OperatorTopics(const OperatorTopics&) = delete;
    OperatorTopics& operator=(const OperatorTopics&) = delete;

private:
    struct Ros;
    std::shared_ptr<RosNode> node_;
    OperatorCommands commands_;
    std::unique_ptr<Ros> ros_;
};

}  // namespace nbv::drivers
