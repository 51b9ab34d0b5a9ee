#pragma once
// Between ROS 1's camera messages and the engine's images (private to drivers/ros): what the live
// camera (ros_camera.cpp) and a bag's replay (session_bag.cpp) both read.
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <optional>
#include <string>

#include "nbv/engine/acquisition/camera_model.hpp"

namespace nbv::drivers {

/// The message's pixels as RGB; empty for an encoding we do not read (`why` says so).
inline RgbImage rgb_of(const sensor_msgs::Image& m, std::string& why) {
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


/// The pinhole of a CameraInfo's K; nullopt where it holds none (zero size or focal length).
inline std::optional<PinholeCamera> pinhole_of(const sensor_msgs::CameraInfo& m) {
    if (m.width == 0 || m.height == 0 || !(m.K[0] > 0) || !(m.K[4] > 0)) return std::nullopt;
    PinholeCamera c;
    c.width_px = static_cast<int>(m.width), c.height_px = static_cast<int>(m.height);
    c.fx_px = m.K[0], c.fy_px = m.K[4], c.cx_px = m.K[2], c.cy_px = m.K[5];
    return c;
}

}  // namespace nbv::drivers
