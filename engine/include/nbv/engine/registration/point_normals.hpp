#pragma once
// Normals for recorded clouds that come without the depth image's grid (PCD or PLY files, 3DTK
// scans): a principal component analysis of each point's neighbourhood, taken from a grid of
// space instead of the grid of the image: the first and second moments of the points are summed
// per cell of 2/3 radius once, and a point's neighbourhood is the 3 x 3 x 3 cells around it
// (27 lookups a point, whatever the density; never a search).
// Depth images from our scanner keep their grid normals (see triangulation.hpp).
#include <Eigen/Core>
#include <vector>

#include "nbv/engine/registration/surfel_cloud.hpp"

namespace nbv {

struct NormalEstimationParams {
    double radius_m = 0.15;     ///< neighbourhood: the 3 x 3 x 3 cells of 2/3 this size
    int min_neighbours = 5;     ///< fewer: no normal, the point is left out
    /// Largest surface variation lambda_min / (sum of eigenvalues) accepted; 1/3 is isotropic.
    double max_surface_variation = 0.2;
};

/// Unit normals oriented toward `viewpoint` (the sensor, in the cloud's frame); a zero vector
/// where a point has too few neighbours or no clear plane.
std::vector<Eigen::Vector3f> estimate_normals(const std::vector<Eigen::Vector3f>& points,
                                              const Eigen::Vector3f& viewpoint,
                                              const NormalEstimationParams& params = {});

/// The points' noise about their local planes: the median, over the neighbourhoods that give a
/// normal as estimate_normals takes them (in a sample of some 16k of the points), of the RMS
/// distance of their points from the fitted plane. Measured with the default radius: our
/// simulated images 1.5-1.9 mm (after the mean filter), PCL's room scans 5.6-5.9 mm, the 3DTK
/// corridor's SICK 7.9-8.1 mm. 0 where no neighbourhood gives a plane.
double surface_noise_m(const std::vector<Eigen::Vector3f>& points, const NormalEstimationParams& params = {});

/// Surfels from bare points, with their surface_noise_m. `normals`, `remission` and `colors`
/// ([0, 1]) may be empty: normals are then estimated, remission set to 0.5 (which makes the
/// remission terms of the ICP inert) and colors to the remission grey. Points without a normal
/// are left out. Throws std::invalid_argument where the sizes disagree.
SurfelCloud surfels_from_points(const std::vector<Eigen::Vector3f>& points,
                                const std::vector<Eigen::Vector3f>& normals,
                                const std::vector<float>& remission,
                                const std::vector<Eigen::Vector3f>& colors,
                                const Eigen::Vector3f& viewpoint,
                                const NormalEstimationParams& params = {});

}  // namespace nbv
