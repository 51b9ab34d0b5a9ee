#pragma once
// PCL GICP as the peer benchmarks run it: both clouds on a voxel grid, then GICP from a guess.
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>

#include <Eigen/Geometry>
#include <vector>

namespace nbv::benchmarks {

inline pcl::PointCloud<pcl::PointXYZ>::Ptr voxelized_xyz(const std::vector<Eigen::Vector3f>& points, float leaf_m) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    for (const Eigen::Vector3f& p : points) cloud->push_back({p.x(), p.y(), p.z()});
    pcl::PointCloud<pcl::PointXYZ>::Ptr out(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setLeafSize(leaf_m, leaf_m, leaf_m);
    grid.setInputCloud(cloud);
    grid.filter(*out);
    return out;
}

struct GicpRun {
    Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
    bool converged = false;
};

/// End to end: voxel grids of leaf_m, pairs within max_correspondence_m.
inline GicpRun run_pcl_gicp(const std::vector<Eigen::Vector3f>& target, const std::vector<Eigen::Vector3f>& source,
                            const Eigen::Isometry3d& guess, float leaf_m = 0.05f,
                            double max_correspondence_m = 0.3, int max_iterations = 100) {
    pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
    gicp.setInputTarget(voxelized_xyz(target, leaf_m));
    gicp.setInputSource(voxelized_xyz(source, leaf_m));
    gicp.setMaxCorrespondenceDistance(max_correspondence_m);
    gicp.setMaximumIterations(max_iterations);
    pcl::PointCloud<pcl::PointXYZ> aligned;
    gicp.align(aligned, guess.matrix().cast<float>());
    GicpRun run;
    run.T_target_source.matrix() = gicp.getFinalTransformation().cast<double>();
    run.converged = gicp.hasConverged();
    return run;
}

}  // namespace nbv::benchmarks
