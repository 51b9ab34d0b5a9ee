#pragma once
// What an ICP linearisation's pairs constrain (icp.cpp): the information per pair in scale-free
// coordinates (rotations as displacements at the source's RMS radius, so that a bunny and a
// building compare), the directions it constrains, and the Gauss-Newton step within them.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nbv/engine/registration/icp.hpp"
#include "nbv/engine/registration/surfel_cloud.hpp"

namespace nbv {

/// The scale-free coordinates of a motion: about the source's centroid c (in the target frame),
/// with rotations scaled to displacements at the RMS radius L around it. delta = M delta_scale_free.
Matrix6d scale_free_basis(const SurfelCloud& source, const Eigen::Isometry3d& T);

/// The motions solved for (columns, in delta coordinates (rotation, translation)): all six, or
/// with IcpParams::planar the yaw about Z and the translation along X and Y.
Eigen::MatrixXd motion_basis(const IcpParams& params);

/// The scale-free information per pair within the motions P, and the change of coordinates Mp
/// from those scale-free ones to P's (delta_P = Mp delta_scale_free).
struct ReducedInformation {
    Eigen::MatrixXd info;
    Eigen::MatrixXd Mp;
};
/// `information` is the pairs' summed information (geometry plus remission, no kernel weights).
ReducedInformation reduced_information(const Matrix6d& information, int pairs, const SurfelCloud& source,
                                       const Eigen::Isometry3d& T, const Eigen::MatrixXd& P);

/// The directions (columns, in delta coordinates) within the motions P that the pairs
/// constrain: scale-free information per pair at least min_information.
Eigen::MatrixXd constrained_directions(const Matrix6d& information, int pairs, const SurfelCloud& source,
                                       const Eigen::Isometry3d& T, double min_information,
                                       const Eigen::MatrixXd& P);

/// The Gauss-Newton step of the system H delta = -g restricted to the directions B; the others
/// keep their value.
Eigen::Matrix<double, 6, 1> constrained_step(const Matrix6d& H, const Eigen::Matrix<double, 6, 1>& g,
                                             const Eigen::MatrixXd& B);

}  // namespace nbv
