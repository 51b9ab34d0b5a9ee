#include "nbv/drivers/ros/ros_node.hpp"

#include <ros/ros.h>

#include <chrono>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace nbv::drivers {

struct RosNode::Spinner {
    explicit Spinner(int threads) : spinner(static_cast<std::uint32_t>(threads)) { spinner.start(); }
    ~Spinner() { spinner.stop(); }
    ros::AsyncSpinner spinner;
};

namespace {
std::mutex node_mutex;
std::weak_ptr<RosNode> the_node;
std::string started_as;
}  // namespace

std::shared_ptr<RosNode> RosNode::start(const std::string& name, const std::map<std::string, std::string>& remappings,
                                        double master_wait_s, int threads) {
    const std::lock_guard<std::mutex> lock(node_mutex);
    if (std::shared_ptr<RosNode> node = the_node.lock()) {
        if (name != started_as) throw std::runtime_error("ROS: this process is node '" + started_as + "' already, not '" + name + "'");
        return node;
    }
    if (!ros::isInitialized()) {
        // Our own signal handling (the station's SignalWatch): no SIGINT handler of ROS's.
        ros::init(ros::M_string(remappings.begin(), remappings.end()), name, ros::init_options::NoSigintHandler);
        started_as = name;
    } else if (name != started_as) {
        throw std::runtime_error("ROS: this process was node '" + started_as + "', not '" + name + "'");
    }
    const char* uri = std::getenv("ROS_MASTER_URI");
    const std::string master = uri ? uri : "http://localhost:11311 (ROS_MASTER_URI unset)";
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(master_wait_s);
    while (!ros::master::check()) {
        if (std::chrono::steady_clock::now() > until) {
            throw std::runtime_error("ROS: no master answers at " + master + " (is roscore running?)");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::shared_ptr<RosNode> node(new RosNode());
    ros::start();
    node->handle_ = std::make_unique<ros::NodeHandle>();
    node->spinner_ = std::make_unique<Spinner>(threads);
    the_node = node;
    return node;
}

RosNode::~RosNode() {
    spinner_.reset();
    handle_.reset();
}

bool RosNode::ok() const { return ros::ok(); }

std::optional<std::string> RosNode::string_param(const std::string& name) const {
    std::string value;
    if (!handle_->getParam(name, value)) return std::nullopt;
    return value;
}

}  // namespace nbv::drivers
