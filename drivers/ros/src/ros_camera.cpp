#include "nbv/drivers/ros/ros_camera.hpp"

#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <chrono>
#include <mutex>
#include <thread>

namespace nbv::drivers {
namespace {

/// The message's pixels as RGB; empty for an encoding we do not read (`why` says so).
RgbImage rgb_of(const sensor_msgs::Image& m, std::string& why) {
    RgbImage out;
    const int channels = m.encoding == "rgb8" || m.encoding == "bgr8" ? 3 : m.encoding == "mono8" ? 1 : 0;
    if (channels == 0) return why = "the image's encoding '" + m.encoding + "' is not rgb8, bgr8 or mono8", out;
    if (m.step < m.width * channels || m.data.size() < static_cast<std::size_t>(m.step) * m.height) {
        return why = "the image's step or data do not fit its size", out;
    }
    out.width = static_cast<int>(m.width), out.height = static_cast<int>(m.height);
    out.rgb.resize(3u * m.width * m.height);
    for (std::uint32_t y = 0; y < m.height; ++y) {
        const std::uint8_t* row = &m.data[static_cast<std::size_t>(y) * m.step];
        for (std::uint32_t x = 0; x < m.width; ++x) {
            std::uint8_t* p = out.pixel(static_cast<int>(x), static_cast<int>(y));
            if (channels == 1) {
                p[0] = p[1] = p[2] = row[x];
            } else if (m.encoding == "rgb8") {
                p[0] = row[3 * x], p[1] = row[3 * x + 1], p[2] = row[3 * x + 2];
            } else {
                p[0] = row[3 * x + 2], p[1] = row[3 * x + 1], p[2] = row[3 * x];
            }
        }
    }
    return out;
}

}  // namespace

struct RosCamera::Ros {
    ros::Subscriber image, info;
    std::mutex mutex;
    sensor_msgs::Image::ConstPtr last;
    std::optional<PinholeCamera> pinhole;
};

RosCamera::RosCamera(std::shared_ptr<RosNode> node, RosCameraConfig config)
    : node_(std::move(node)), config_(std::move(config)), ros_(std::make_unique<Ros>()) {
    ros::NodeHandle& nh = node_->handle();
    ros_->image = nh.subscribe<sensor_msgs::Image>(config_.image_topic, 2, [this](const sensor_msgs::Image::ConstPtr& m) {
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->last = m;
    });
    ros_->info = nh.subscribe<sensor_msgs::CameraInfo>(config_.info_topic, 2, [this](const sensor_msgs::CameraInfo::ConstPtr& m) {
        if (m->width == 0 || m->height == 0 || !(m->K[0] > 0) || !(m->K[4] > 0)) return;
        PinholeCamera c;
        c.width_px = static_cast<int>(m->width), c.height_px = static_cast<int>(m->height);
        c.fx_px = m->K[0], c.fy_px = m->K[4], c.cx_px = m->K[2], c.cy_px = m->K[5];
        const std::lock_guard<std::mutex> lock(ros_->mutex);
        ros_->pinhole = c;
    });
}

RosCamera::~RosCamera() = default;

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
        {
            const std::lock_guard<std::mutex> lock(ros_->mutex);
            m = ros_->last;
        }
        if (m && m->header.stamp >= asked) {
            error_.clear();
            RgbImage out = rgb_of(*m, error_);
            if (!out.empty() && (out.width != intrinsics_.width_px || out.height != intrinsics_.height_px)) {
                error_ = "the image is " + std::to_string(out.width) + " x " + std::to_string(out.height) +
                         ", its CameraInfo " + std::to_string(intrinsics_.width_px) + " x " + std::to_string(intrinsics_.height_px);
                return {};
            }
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
