#include "icp_information.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace nbv {

// The scale-free coordinates of a motion: about the source's centroid c (in the target frame),
// with rotations scaled to displacements at the RMS radius L around it, so that information
// eigenvalues compare between a bunny and a building. delta = M delta_scale_free.
Matrix6d scale_free_basis(const SurfelCloud& source, const Eigen::Isometry3d& T) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : source.points) c += T * p.cast<double>();
    c /= std::max<std::size_t>(1, source.size());
    double sq = 0;
    for (const auto& p : source.points) sq += (T * p.cast<double>() - c).squaredNorm();
    const double L = std::max(std::sqrt(sq / std::max<std::size_t>(1, source.size())), 1e-9);
    // A perturbation (w, v) about c is (w, v + c x w) about the origin.
    Matrix6d A = Matrix6d::Identity();
    Eigen::Matrix3d c_hat;
    c_hat << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
    A.bottomLeftCorner<3, 3>() = c_hat;
    Matrix6d S = Matrix6d::Identity();
    S.diagonal().head<3>().setConstant(1.0 / L);
    return A * S;
}

/// The motions solved for (columns, in delta coordinates (rotation, translation)): all six, or
/// with IcpParams::planar the yaw about Z and the translation along X and Y.
Eigen::MatrixXd motion_basis(const IcpParams& params) {
    if (!params.planar) return Eigen::MatrixXd::Identity(6, 6);
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(6, 3);
    P(2, 0) = P(3, 1) = P(4, 2) = 1.0;
    return P;
}

/// The scale-free information per pair (geometry plus remission) within the motions P, and the
/// change of coordinates Mp from those scale-free ones to P's (delta_P = Mp delta_scale_free).
/// scale_free_basis maps P's span onto itself for both P of motion_basis (a yaw about the
/// centroid is a yaw and a horizontal translation), so Mp = P^T M P.
ReducedInformation reduced_information(const Matrix6d& information, int pairs, const SurfelCloud& source,
                                       const Eigen::Isometry3d& T, const Eigen::MatrixXd& P) {
    const Matrix6d M = scale_free_basis(source, T);
    ReducedInformation r;
    r.Mp = P.transpose() * M * P;
    r.info = r.Mp.transpose() * (P.transpose() * (information / std::max(1, pairs)) * P) * r.Mp;
    return r;
}

/// The directions (columns, in delta coordinates) within the motions P that the pairs
/// constrain: scale-free information per pair at least min_information.
Eigen::MatrixXd constrained_directions(const Matrix6d& information, int pairs, const SurfelCloud& source,
                                       const Eigen::Isometry3d& T, double min_information,
                                       const Eigen::MatrixXd& P) {
    const ReducedInformation r = reduced_information(information, pairs, source, T, P);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(r.info);
    Eigen::MatrixXd B(6, 0);
    for (int k = 0; k < eig.eigenvalues().size(); ++k) {
        if (eig.eigenvalues()[k] < min_information) continue;
        B.conservativeResize(6, B.cols() + 1);
        B.col(B.cols() - 1) = P * (r.Mp * eig.eigenvectors().col(k));
    }
    return B;
}

/// The Gauss-Newton step restricted to the directions B; the others keep their value.
Eigen::Matrix<double, 6, 1> constrained_step(const Matrix6d& H, const Eigen::Matrix<double, 6, 1>& g,
                                             const Eigen::MatrixXd& B) {
    if (B.cols() == 6) return H.ldlt().solve(-g);
    if (B.cols() == 0) return Eigen::Matrix<double, 6, 1>::Zero();
    const Eigen::MatrixXd Hr = B.transpose() * H * B;
    const Eigen::VectorXd gr = B.transpose() * g;
    return B * Hr.ldlt().solve(-gr);
}

}  // namespace nbv
