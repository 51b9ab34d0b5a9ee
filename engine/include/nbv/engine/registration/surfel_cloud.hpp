#pragma once
// Registration's view of a depth image: points with their grid normals, remission and color,
// and a weight (how many raw points a surfel stands for after voxel averaging).
#include <Eigen/Geometry>
#include <vector>

#include "nbv/engine/acquisition/scan_mesh.hpp"

namespace nbv {

struct SurfelCloud {
    std::vector<Eigen::Vector3f> points;
    std::vector<Eigen::Vector3f> normals;  ///< unit, or zero where unknown (left out by voxel_downsample)
    std::vector<float> remission;          ///< [0, 1]
    std::vector<Eigen::Vector3f> color;    ///< [0, 1] per channel
    std::vector<float> weight;
    /// The sensor's noise in the points this cloud was made from: the RMS distance of the raw
    /// points from their local planes (surface_noise_m, point_normals.hpp) [m]; 0 where unknown.
    /// Registration judges its residuals against it.
    double noise_m = 0.0;

    std::size_t size() const { return points.size(); }
    bool empty() const { return points.empty(); }
    void reserve(std::size_t n);
    void push_back(const Eigen::Vector3f& p, const Eigen::Vector3f& n, float r,
                   const Eigen::Vector3f& c, float w);
    /// Appends `other` moved by T_this_other; the noise becomes the surfel-weighted RMS of both.
    void append(const SurfelCloud& other, const Eigen::Isometry3d& T_this_other);
};

/// The mesh's vertices as surfels (normals from the image grid, colors scaled to [0, 1]), with
/// the vertices' noise measured about their local planes.
SurfelCloud surfels_from_mesh(const ScanMesh& mesh);

/// Averages the surfels in each cube of side voxel_m (normals re-normalised, weights summed;
/// the raw points' noise_m kept).
/// The result is ordered by voxel key, so the same input gives the same output.
SurfelCloud voxel_downsample(const SurfelCloud& cloud, double voxel_m);

}  // namespace nbv
