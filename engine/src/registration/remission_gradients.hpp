#pragma once
// The target's remission gradients for the ICP's remission term (icp.cpp): per surfel, the
// gradient of remission in its tangent plane, fitted to its neighbours within a radius.
#include <Eigen/Core>
#include <vector>

#include "nbv/engine/registration/surfel_cloud.hpp"
#include "nbv/engine/registration/voxel_hash.hpp"

namespace nbv {

// Least-squares remission gradient of each surfel in its tangent plane, from its neighbours.
// With min_f > 0, a gradient its neighbours do not support against the level's remission noise
// is shrunk towards zero: d * max(0, 1 - min_f / F), F = (the fit's explained sum of squares / 2)
// / sigma^2. sigma^2 is the noise_quantile of all surfels' residual variances about their fits:
// most neighbourhoods hold one material, so their scatter is the sensor's noise. On a surface of
// one material that noise alone fits gradients whose information, summed over thousands of
// pairs, looks like texture; an edge or a ridge (a grout line) stands far above it, even where a
// plane fits it badly (its own residual then is large, which is why F is not taken against it).
// `cloud` must be sorted by `hash`'s cells. Deterministic whatever the thread count.
std::vector<Eigen::Vector3f> remission_gradients(const SurfelCloud& cloud, const VoxelHash& hash,
                                                 double radius, double min_f, double noise_quantile,
                                                 int threads);

}  // namespace nbv
