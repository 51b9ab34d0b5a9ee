#include "nbv/drivers/camera/camera_intrinsics.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "nbv/drivers/io/scan_files.hpp"  // FileError

namespace nbv::drivers {

CameraIntrinsics read_camera_intrinsics(const std::filesystem::path& path) {
    const auto bad = [&](const std::string& what) { return FileError(path.string() + ": " + what); };
    cv::FileStorage fs;
    try {
        if (!fs.open(path.string(), cv::FileStorage::READ)) throw bad("not a readable OpenCV YAML file");
    } catch (const cv::Exception& e) {
        throw bad(std::string("not an OpenCV YAML file (") + e.what() + ")");
    }
    CameraIntrinsics out;
    cv::Mat K, d;
    int w = 0, h = 0;
    try {
        fs["image_width"] >> w;
        fs["image_height"] >> h;
        fs["camera_matrix"] >> K;
        fs["distortion_coefficients"] >> d;
    } catch (const cv::Exception& e) {
        throw bad(std::string("malformed entry (") + e.what() + ")");
    }
    if (w <= 0 || h <= 0 || w > 16384 || h > 16384) throw bad("image_width and image_height must be in [1, 16384]");
    if (K.rows != 3 || K.cols != 3) throw bad("camera_matrix must be a 3 x 3 matrix");
    K.convertTo(K, CV_64F);
    const double fx = K.at<double>(0, 0), fy = K.at<double>(1, 1);
    if (!(fx > 0) || !(fy > 0)) throw bad("camera_matrix needs positive focal lengths");
    out.pinhole.width_px = w, out.pinhole.height_px = h;
    out.pinhole.fx_px = fx, out.pinhole.fy_px = fy;
    out.pinhole.cx_px = K.at<double>(0, 2), out.pinhole.cy_px = K.at<double>(1, 2);
    if (!d.empty()) {
        if (d.total() < 4 || d.total() > 14) throw bad("distortion_coefficients must hold 4 to 14 numbers");
        d.convertTo(d, CV_64F);
        for (std::size_t i = 0; i < d.total(); ++i) out.distortion.push_back(d.at<double>(static_cast<int>(i)));
    }
    return out;
}

void write_camera_intrinsics(const std::filesystem::path& path, const CameraIntrinsics& in, double rms_px) {
    const std::string part = path.string() + ".part.yaml";  // OpenCV picks the format by the name
    {
        cv::FileStorage fs(part, cv::FileStorage::WRITE);
        if (!fs.isOpened()) throw FileError(path.string() + ": cannot be written");
        const PinholeCamera& p = in.pinhole;
        fs << "image_width" << p.width_px << "image_height" << p.height_px;
        fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << p.fx_px, 0, p.cx_px, 0, p.fy_px, p.cy_px, 0, 0, 1);
        // No distortion is five zeros (what OpenCV's calibration writes for a perfect lens).
        const cv::Mat d = in.distortion.empty() ? cv::Mat::zeros(1, 5, CV_64F) : cv::Mat(in.distortion, true).reshape(1, 1);
        fs << "distortion_coefficients" << d;
        fs << "rms_px" << rms_px;
    }
    std::filesystem::rename(part, path);
}

ChessboardCalibration calibrate_chessboard(const std::vector<std::filesystem::path>& images, int columns, int rows,
                                           double square_m) {
    if (columns < 3 || rows < 3 || columns == rows || !(square_m > 0)) {
        throw std::invalid_argument("chessboard: at least 3 x 3 inner corners, not square (so its turn is known), and a positive square size");
    }
    const cv::Size board(columns, rows);
    std::vector<cv::Point3f> corners_board;
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < columns; ++c) corners_board.emplace_back(c * square_m, r * square_m, 0.0f);
    }
    ChessboardCalibration out;
    std::vector<std::vector<cv::Point3f>> object;
    std::vector<std::vector<cv::Point2f>> seen;
    cv::Size size;
    for (const std::filesystem::path& path : images) {
        const cv::Mat gray = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
        if (gray.empty()) throw FileError(path.string() + ": not a readable image");
        if (size.area() == 0) size = gray.size();
        if (gray.size() != size) throw FileError(path.string() + ": not the size of the images before it");
        std::vector<cv::Point2f> corners;
        if (!cv::findChessboardCorners(gray, board, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
            out.refused.push_back(path.filename().string());
            continue;
        }
        cv::cornerSubPix(gray, corners, cv::Size(5, 5), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
        seen.push_back(std::move(corners));
        object.push_back(corners_board);
    }
    out.images_used = static_cast<int>(seen.size());
    if (out.images_used < 3) {
        throw std::invalid_argument("chessboard: found in " + std::to_string(out.images_used) + " of " +
                                    std::to_string(images.size()) + " images, at least 3 are needed");
    }
    cv::Mat K, d;
    std::vector<cv::Mat> rvecs, tvecs;
    out.rms_px = cv::calibrateCamera(object, seen, size, K, d, rvecs, tvecs);
    PinholeCamera& p = out.intrinsics.pinhole;
    p.width_px = size.width, p.height_px = size.height;
    p.fx_px = K.at<double>(0, 0), p.fy_px = K.at<double>(1, 1), p.cx_px = K.at<double>(0, 2), p.cy_px = K.at<double>(1, 2);
    for (std::size_t i = 0; i < d.total(); ++i) out.intrinsics.distortion.push_back(d.at<double>(static_cast<int>(i)));
    return out;
}

}  // namespace nbv::drivers
