#pragma once
// A ROS camera behind the engine's Camera: sensor_msgs/Image on `image_topic` (rgb8, bgr8 or
// mono8; a rectified image, as image_proc's image_rect_color, or with `raw` the camera's own,
// undistorted here by the CameraInfo's D) with its sensor_msgs/CameraInfo on `info_topic` (K
// gives the pinhole). capture() takes the first image
// stamped after it was asked for (the robot stands still for the image), or none within
// `frame_timeout_s` (an empty image: the scan stays uncoloured, last_error() says why).
#include <memory>
#include <optional>
#include <string>

#include "nbv/drivers/ros/ros_node.hpp"
#include "nbv/engine/sensors.hpp"

namespace nbv::drivers {

struct RosCameraConfig {
    std::string image_topic = "camera/image_rect_color";
    std::string info_topic = "camera/camera_info";
    /// The images are the camera's raw ones (image_raw): undistorted here by their CameraInfo's D
    /// (camera_undistortion.hpp) into the pinhole of its K.
    bool raw = false;
    double frame_timeout_s = 3.0;
};

class RosCamera final : public Camera {
public:
    RosCamera(std::shared_ptr<RosNode> node, RosCameraConfig config);
    ~RosCamera() override;
    RosCamera(const RosCamera&) = delete;
    RosCamera& operator=(const RosCamera&) = delete;

    /// Waits up to `wait_s` for the first CameraInfo; its pinhole (nullopt: none came).
    std::optional<PinholeCamera> wait_for_info(double wait_s);
    /// The camera's frame as its CameraInfo names it (empty before the first).
    std::string frame() const;
    const PinholeCamera& intrinsics() const override { return intrinsics_; }
    RgbImage capture() override;
    const std::string& last_error() const { return error_; }
    /// The stamp of the last picture capture() gave (0 before any).
    double last_stamp_s() const { return last_stamp_s_; }

private:
    struct Ros;
    std::shared_ptr<RosNode> node_;
    RosCameraConfig config_;
    std::unique_ptr<Ros> ros_;
    PinholeCamera intrinsics_;
    std::string error_;
    double last_stamp_s_ = 0.0;
};

}  // namespace nbv::drivers
