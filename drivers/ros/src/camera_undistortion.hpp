#pragma once
// A raw camera's pictures made ideal pinhole ones (private to drivers/ros): undistorted by their
// sensor_msgs/CameraInfo's D (plumb_bob or rational_polynomial, OpenCV's model; equidistant as
// OpenCV's fisheye) into the pinhole of its K, as image_proc's image_rect does. The live camera
// (ros_camera.cpp) and a bag's replay (session_bag.cpp) both use it for raw image topics.
#include <sensor_msgs/CameraInfo.h>

#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "nbv/engine/acquisition/camera_model.hpp"

namespace nbv::drivers {

class Undistortion {
public:
    /// The undistortion of `m`'s camera; nullopt with `why` where its model is none of those
    /// above, or its K or size is empty.
    static std::optional<Undistortion> of(const sensor_msgs::CameraInfo& m, std::string& why);
    /// `raw` undistorted (bilinear); empty where `raw` is not the CameraInfo's size.
    RgbImage apply(const RgbImage& raw) const;

private:
    cv::Mat map_x_, map_y_;
};

}  // namespace nbv::drivers
