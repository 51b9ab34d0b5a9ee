#include "cloud_conversions.hpp"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ros_conversions.hpp"

namespace nbv::drivers {
namespace {

/// The field `name` where it is one float32.
bool has_float_field(const sensor_msgs::PointCloud2& m, const std::string& name) {
    return std::any_of(m.fields.begin(), m.fields.end(), [&](const sensor_msgs::PointField& f) {
        return f.name == name && f.datatype == sensor_msgs::PointField::FLOAT32 && f.count == 1;
    });
}

/// `m`'s points moved by `T` and their remission (empty without an intensity field).
void sweep_points(const sensor_msgs::PointCloud2& m, const Eigen::Isometry3d& T, std::vector<Eigen::Vector3f>& points,
                  std::vector<float>& remission) {
    const Eigen::Affine3f Tf = T.cast<float>();
    const std::size_t n = static_cast<std::size_t>(m.width) * m.height;
    points.reserve(n);
    sensor_msgs::PointCloud2ConstIterator<float> x(m, "x"), y(m, "y"), z(m, "z");
    for (std::size_t k = 0; k < n; ++k, ++x, ++y, ++z) points.push_back(Tf * Eigen::Vector3f(*x, *y, *z));
    if (!has_float_field(m, "intensity")) return;
    remission.reserve(n);
    sensor_msgs::PointCloud2ConstIterator<float> i(m, "intensity");
    for (std::size_t k = 0; k < n; ++k, ++i) remission.push_back(std::isfinite(*i) ? std::max(0.0f, *i) : 0.0f);
    const float top = remission.empty() ? 0.0f : *std::max_element(remission.begin(), remission.end());
    if (top > 1.0f) {
        for (float& r : remission) r /= top;
    }
}

}  // namespace

SweepProblem sweep_image(const sensor_msgs::PointCloud2& m, const tf2::BufferCore& tf, const std::string& base_frame,
                         const Eigen::Isometry3d& T_scanner_robot, const RosiGeometry& geometry, DepthImage& image,
                         CloudImageReport* report, std::string& why) {
    if (!has_float_field(m, "x") || !has_float_field(m, "y") || !has_float_field(m, "z")) {
        why = "the sweep has no float32 fields x, y and z";
        return SweepProblem::NoPoints;
    }
    Eigen::Isometry3d T_base_cloud = Eigen::Isometry3d::Identity();
    if (m.header.frame_id != base_frame) {
        const std::optional<Eigen::Isometry3d> T = transform_at(tf, base_frame, m.header.frame_id, m.header.stamp, &why);
        if (!T) {
            why = "no tf from " + base_frame + " to the sweep's frame '" + m.header.frame_id + "': " + why;
            return SweepProblem::NoTf;
        }
        T_base_cloud = *T;
    }
    std::vector<Eigen::Vector3f> points;
    std::vector<float> remission;
    sweep_points(m, T_scanner_robot * T_base_cloud, points, remission);
    image = cloud_image(points, remission, geometry, report);
    image.stamp_s = m.header.stamp.toSec();
    return SweepProblem::None;
}

}  // namespace nbv::drivers
