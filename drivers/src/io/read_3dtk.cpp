// 3DTK/slam6d scans: scanNNN.3d (x y z per line, cm, left-handed) and scanNNN.pose.
#include <cmath>

#include "nbv/drivers/io/recorded_scans.hpp"
#include "parse_support.hpp"

namespace nbv::drivers {
namespace {

constexpr double kMinRange_m = 0.2;   // 3DTK's "no return" values sit at about 10 cm
constexpr double kMaxRange_m = 30.0;  // and the clip value at 32.76 m

Eigen::Matrix3d handedness_change() {
    Eigen::Matrix3d C;
    C << 0, 0, 1, -1, 0, 0, 0, 1, 0;
    return C;
}

Eigen::Isometry3d read_pose_file(const std::filesystem::path& path) {
    const std::string text = parse::read_all(path);
    parse::LineReader reader{text};
    Eigen::Vector3d v[2];
    std::size_t found = 0;
    for (std::string line; found < 2 && reader.next(line);) {
        const auto words = parse::split_words(line);
        if (words.empty()) continue;
        if (words.size() != 3) {
            throw parse::error_at(path, reader.line, "expected 3 numbers, found " +
                                                         std::to_string(words.size()));
        }
        for (int k = 0; k < 3; ++k) {
            v[found][k] = parse::number(words[k], path, reader.line);
            if (!std::isfinite(v[found][k])) throw parse::error_at(path, reader.line, "not a finite number");
        }
        ++found;
    }
    if (found < 2) {
        throw parse::error_at(path, reader.line,
                              "truncated: a pose needs a translation line and an angle line");
    }
    return pose_from_3dtk(v[0], v[1]);
}

}  // namespace

Eigen::Vector3f point_from_3dtk(const Eigen::Vector3d& p_cm) {
    return (handedness_change() * p_cm / 100.0).cast<float>();
}

Eigen::Isometry3d pose_from_3dtk(const Eigen::Vector3d& t_cm, const Eigen::Vector3d& euler_deg) {
    const Eigen::Vector3d a = euler_deg * M_PI / 180.0;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    const Eigen::Matrix3d C = handedness_change();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = C * R * C.transpose();
    T.translation() = C * t_cm / 100.0;
    return T;
}

RecordedScan read_3dtk_scan(const std::filesystem::path& path) {
    RecordedScan scan;
    scan.name = path.stem().string();
    const std::string text = parse::read_all(path);
    std::size_t line_no = 0, start = 0;
    scan.points.reserve(text.size() / 24);
    while (start < text.size()) {
        std::size_t stop = text.find('\n', start);
        if (stop == std::string::npos) stop = text.size();
        ++line_no;
        const char* p = text.c_str() + start;
        const char* end = text.c_str() + stop;
        start = stop + 1;
        while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
        if (p == end) continue;
        Eigen::Vector3d v;
        for (int k = 0; k < 3; ++k) {
            char* next = nullptr;
            v[k] = std::strtod(p, &next);
            if (next == p || next > end) {
                throw parse::error_at(path, line_no, "expected 3 numbers x y z (cm)");
            }
            p = next;
        }
        if (p < end && !std::isspace(static_cast<unsigned char>(*p))) {
            throw parse::error_at(path, line_no, "not a number after the third value");
        }
        if (!v.allFinite()) throw parse::error_at(path, line_no, "NaN or infinite coordinate");
        const double range_m = v.norm() / 100.0;
        if (range_m < kMinRange_m || range_m > kMaxRange_m) {
            ++scan.dropped;
            continue;
        }
        scan.points.push_back(point_from_3dtk(v));
    }
    if (scan.points.empty()) throw parse::error_at(path, line_no, "no valid points");
    std::filesystem::path pose = path;
    pose.replace_extension(".pose");
    if (parse::something_at(pose)) scan.T_map_scan = read_pose_file(pose);
    return scan;
}

}  // namespace nbv::drivers
