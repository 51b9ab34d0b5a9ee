#include "nbv/drivers/ros/ros_camera.hpp"

#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <chrono>
#include <mutex>
#include <thread>

#include "camera_conversions.hpp"
#include "camera_undistortion.hpp"

namespace nbv::drivers {

struct RosCamera::Ros {
    ros::Subscriber image, info;
    std::mutex mutex;
    sensor_msgs::Image::ConstPtr last;
    std::optional<PinholeCamera> pinhole;
    std::string frame;  ///< the CameraInfo's
    std::optional<Undistortion> undistortion;  ///< of a raw camera, from its first usable CameraInfo
    std::string undistortion_error;
};

RosCamera::RosCamera(std::shared_ptr<RosNode> node, RosCameraConfig config)
    : node_(std::move(node)), config_(std::move(config)), ros_(std::make_unique<Ros>()) {
    ros::NodeHandle& nh = node_->handle();
    ros_->image = nh.subscribe<sensor_msgs::Image>(config_.image_topic, 2, [this](const sensor_msgs::Image::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->last = m;
    });
    ros_->info = nh.subscribe<sensor_msgs::CameraInfo>(config_.info_topic, 2, [this](const sensor_msgs::CameraInfo::ConstPtr& m) {
        const std::optional<PinholeCamera> c = pinhole_of(*m);
        if (!c) return;
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->pinhole = c;
        ros_->frame = m->header.frame_id;
        if (config_.raw && !ros_->undistortion) ros_->undistortion = Undistortion::of(*m, ros_->undistortion_error);
    });
}

RosCamera::~RosCamera() = default;

std::string RosCamera::frame() const {
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    return ros_->frame;
}

std::optional<PinholeCamera> RosCamera::wait_for_info(double wait_s) {
    for (const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);;) {
        {
            const std::lock_guard<std::mutex> lock(ros_->mutex);
            if (ros_->pinhole) return intrinsics_ = *ros_->pinhole;
        }
        if (std::chrono::steady_clock::now() > until) return std::nullopt;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
}

RgbImage RosCamera::capture() {
    const ros::Time asked = ros::Time::now();
    for (const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(config_.frame_timeout_s);;) {
        sensor_msgs::Image::ConstPtr m;
        std::optional<Undistortion> undistortion;
        {
            const std::lock_guard<std::mutex> lock(ros_->mutex);
            m = ros_->last;
            if (config_.raw && !ros_->undistortion) {
                error_ = "the raw camera's CameraInfo cannot undistort it: " + ros_->undistortion_error;
                return {};
            }
            undistortion = ros_->undistortion;
        }
        if (m && m->header.stamp >= asked) {
            error_.clear();
            RgbImage out = rgb_of(*m, error_);
            if (undistortion && !out.empty()) out = undistortion->apply(out);
            if (!out.empty() && (out.width != intrinsics_.width_px || out.height != intrinsics_.height_px)) {
                error_ = "the image is " + std::to_string(out.width) + " x " + std::to_string(out.height) +
                         ", its CameraInfo " + std::to_string(intrinsics_.width_px) + " x " + std::to_string(intrinsics_.height_px);
                return {};
            }
            if (!out.empty()) last_stamp_s_ = m->header.stamp.toSec();  // the picture given
            return out;
        }
        if (std::chrono::steady_clock::now() > until) {
            error_ = "no image on " + config_.image_topic + " within " + std::to_string(config_.frame_timeout_s) + " s";
            return {};
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
}

}  // namespace nbv::drivers
