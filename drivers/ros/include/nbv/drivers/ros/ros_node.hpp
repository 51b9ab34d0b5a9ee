#pragma once
// This process as one ROS 1 node (roscpp allows one per process): started once with its name,
// the master from ROS_MASTER_URI as ROS's tools take it, callbacks served on its own threads,
// shut down when the last user lets go. Names are ROS names: relative topic names resolve in the
// node's namespace (ROS_NAMESPACE, __ns:=) and can be remapped (`from:=to` in `remappings`).
#include <map>
#include <memory>
#include <optional>
#include <string>

namespace ros {
class NodeHandle;
}

namespace nbv::drivers {

class RosNode {
public:
    /// Starts the node (ros::init, an async spinner with `threads` threads) and waits up to
    /// `master_wait_s` for the master. Throws std::runtime_error naming ROS_MASTER_URI where none
    /// answers, or where another node of another name was started in this process.
    static std::shared_ptr<RosNode> start(const std::string& name, const std::map<std::string, std::string>& remappings = {},
                                          double master_wait_s = 10.0, int threads = 2);
    ~RosNode();
    RosNode(const RosNode&) = delete;
    RosNode& operator=(const RosNode&) = delete;

    ros::NodeHandle& handle() { return *handle_; }
    /// The string parameter `name` on the master (resolved as a topic name is), nullopt where it
    /// is not set or not a string.
    std::optional<std::string> string_param(const std::string& name) const;
    /// Whether ROS is still up (no shutdown asked, the master not lost for good).
    bool ok() const;

private:
    RosNode() = default;
    std::unique_ptr<ros::NodeHandle> handle_;
    struct Spinner;
    std::unique_ptr<Spinner> spinner_;
};

}  // namespace nbv::drivers
