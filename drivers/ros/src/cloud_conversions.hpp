#pragma once
// A sweep's points (sensor_msgs/PointCloud2) for the engine (private to drivers/ros): what the
// live RosCloudScanner and a bag's replay both do with one.
#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace nbv::drivers {

/// `m`'s points moved by `T` (into the scanner frame) and its remission (empty without an
/// `intensity` field; in [0, 1] as it is, scaled by the sweep's largest where that is above 1);
/// false with `why` where `m` has no float32 x, y and z.
bool sweep_points(const sensor_msgs::PointCloud2& m, const Eigen::Isometry3d& T, std::vector<Eigen::Vector3f>& points,
                  std::vector<float>& remission, std::string& why);

}  // namespace nbv::drivers
