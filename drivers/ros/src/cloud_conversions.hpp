#pragma once
// A sweep (sensor_msgs/PointCloud2) as the engine's depth image (private to drivers/ros): what the
// live RosCloudScanner and a bag's replay both do with one.
#include <sensor_msgs/PointCloud2.h>
#include <tf2/buffer_core.h>

#include <Eigen/Geometry>
#include <string>

#include "nbv/engine/acquisition/cloud_image.hpp"

namespace nbv::drivers {

enum class SweepProblem {
    None,
    NoTf,      ///< tf has not the sweep's frame in base_frame at its stamp
    NoPoints,  ///< the sweep has no float32 x, y and z
};

/// `m` moved into `base_frame` by `tf` at its stamp (not at all where it is in base_frame), into
/// the scanner frame by `T_scanner_robot`, and put into the cells of `geometry` (cloud_image): its
/// `intensity` field, where it has one, the remission (in [0, 1] as it is, scaled by the sweep's
/// largest where that is above 1). `why` says what a problem was.
SweepProblem sweep_image(const sensor_msgs::PointCloud2& m, const tf2::BufferCore& tf, const std::string& base_frame,
                         const Eigen::Isometry3d& T_scanner_robot, const RosiGeometry& geometry, DepthImage& image,
                         CloudImageReport* report, std::string& why);

}  // namespace nbv::drivers
