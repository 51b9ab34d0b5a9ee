#pragma once
// A real camera behind the engine's Camera: OpenCV's VideoCapture on a V4L2 device (/dev/video0,
// or its number), or a recorded image sequence (a printf pattern such as frames/%04d.png) through
// the same path. Each image is stamped when it was grabbed and its lens distortion removed with
// the intrinsics (camera_intrinsics.hpp), so the engine sees the ideal pinhole image it projects
// into. A camera that gives no image returns an empty one (colorize then leaves the scan
// uncoloured) and says why in last_error().
#include <chrono>
#include <memory>
#include <string>

#include "nbv/drivers/camera/camera_intrinsics.hpp"
#include "nbv/engine/sensors.hpp"

namespace cv {
class VideoCapture;
class Mat;
}  // namespace cv

namespace nbv::drivers {

class VideoCamera final : public Camera {
public:
    /// Throws std::runtime_error naming `source` where it cannot be opened.
    VideoCamera(const std::string& source, CameraIntrinsics intrinsics);
    ~VideoCamera() override;

    const PinholeCamera& intrinsics() const override { return intrinsics_.pinhole; }
    RgbImage capture() override;
    std::chrono::steady_clock::time_point last_stamp() const { return stamp_; }
    const std::string& last_error() const { return error_; }

private:
    std::string source_;
    CameraIntrinsics intrinsics_;
    std::unique_ptr<cv::VideoCapture> capture_;
    std::unique_ptr<cv::Mat> map_x_, map_y_;  ///< the undistortion, computed once
    std::chrono::steady_clock::time_point stamp_{};
    std::string error_;
};

}  // namespace nbv::drivers
