#include "camera_undistortion.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace nbv::drivers {

std::optional<Undistortion> Undistortion::of(const sensor_msgs::CameraInfo& m, std::string& why) {
    if (m.width == 0 || m.height == 0 || !(m.K[0] > 0) || !(m.K[4] > 0)) {
        why = "the CameraInfo has no size or focal length";
        return std::nullopt;
    }
    const cv::Matx33d K(m.K[0], m.K[1], m.K[2], m.K[3], m.K[4], m.K[5], m.K[6], m.K[7], m.K[8]);
    const cv::Size size(static_cast<int>(m.width), static_cast<int>(m.height));
    Undistortion u;
    const cv::Mat D(m.D, true);
    if (m.distortion_model == "plumb_bob" || m.distortion_model == "rational_polynomial") {
        if (m.D.size() != 5 && m.D.size() != 8) {
            why = "the CameraInfo's " + m.distortion_model + " D has " + std::to_string(m.D.size()) + " values, not 5 or 8";
            return std::nullopt;
        }
        cv::initUndistortRectifyMap(K, D, cv::Matx33d::eye(), K, size, CV_32FC1, u.map_x_, u.map_y_);
    } else if (m.distortion_model == "equidistant") {
        if (m.D.size() != 4) {
            why = "the CameraInfo's equidistant D has " + std::to_string(m.D.size()) + " values, not 4";
            return std::nullopt;
        }
        cv::fisheye::initUndistortRectifyMap(K, D, cv::Matx33d::eye(), K, size, CV_32FC1, u.map_x_, u.map_y_);
    } else {
        why = "the distortion model '" + m.distortion_model + "' is not read (plumb_bob, rational_polynomial, equidistant)";
        return std::nullopt;
    }
    return u;
}

RgbImage Undistortion::apply(const RgbImage& raw) const {
    RgbImage out;
    if (raw.width != map_x_.cols || raw.height != map_x_.rows) return out;
    const cv::Mat in(raw.height, raw.width, CV_8UC3, const_cast<std::uint8_t*>(raw.rgb.data()));
    out.width = raw.width, out.height = raw.height;
    out.rgb.resize(raw.rgb.size());
    cv::Mat result(out.height, out.width, CV_8UC3, out.rgb.data());
    cv::remap(in, result, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
    return out;
}

}  // namespace nbv::drivers
