#include "nbv/drivers/camera/video_camera.hpp"

#include <algorithm>
#include <cctype>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

namespace nbv::drivers {

VideoCamera::VideoCamera(const std::string& source, CameraIntrinsics intrinsics)
    : source_(source), intrinsics_(std::move(intrinsics)), capture_(std::make_unique<cv::VideoCapture>()) {
    const bool number = !source.empty() && std::all_of(source.begin(), source.end(), [](unsigned char c) { return std::isdigit(c); });
    const bool device = number || source.rfind("/dev/video", 0) == 0;
    bool opened = false;
    try {
        if (number) {
            opened = capture_->open(std::stoi(source), cv::CAP_V4L2);
        } else {
            opened = capture_->open(source, device ? cv::CAP_V4L2 : cv::CAP_ANY);
        }
    } catch (const cv::Exception& e) {
        throw std::runtime_error("camera " + source + ": " + e.what());
    }
    if (!opened) throw std::runtime_error("camera " + source + ": cannot be opened (no such device or sequence)");
    const PinholeCamera& p = intrinsics_.pinhole;
    if (device) {
        capture_->set(cv::CAP_PROP_FRAME_WIDTH, p.width_px);
        capture_->set(cv::CAP_PROP_FRAME_HEIGHT, p.height_px);
    }
    const cv::Mat K = (cv::Mat_<double>(3, 3) << p.fx_px, 0, p.cx_px, 0, p.fy_px, p.cy_px, 0, 0, 1);
    map_x_ = std::make_unique<cv::Mat>(), map_y_ = std::make_unique<cv::Mat>();
    cv::initUndistortRectifyMap(K, cv::Mat(intrinsics_.distortion, true), cv::Mat(), K, cv::Size(p.width_px, p.height_px),
                                CV_32FC1, *map_x_, *map_y_);
}

VideoCamera::~VideoCamera() = default;

RgbImage VideoCamera::capture() {
    cv::Mat frame;
    error_.clear();
    if (!capture_->grab()) {
        error_ = "camera " + source_ + ": no image (the device stopped, or the sequence ended)";
        return {};
    }
    stamp_ = std::chrono::steady_clock::now();
    capture_->retrieve(frame);
    const PinholeCamera& p = intrinsics_.pinhole;
    if (frame.empty() || frame.cols != p.width_px || frame.rows != p.height_px) {
        error_ = "camera " + source_ + ": an image of " + std::to_string(frame.cols) + " x " + std::to_string(frame.rows) +
                 ", the intrinsics are for " + std::to_string(p.width_px) + " x " + std::to_string(p.height_px);
        return {};
    }
    if (frame.channels() == 1) cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
    cv::Mat ideal, rgb;
    cv::remap(frame, ideal, *map_x_, *map_y_, cv::INTER_LINEAR);
    cv::cvtColor(ideal, rgb, cv::COLOR_BGR2RGB);
    RgbImage out;
    out.width = rgb.cols, out.height = rgb.rows;
    out.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
    return out;
}

}  // namespace nbv::drivers
