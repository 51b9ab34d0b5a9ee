#include "nbv/engine/registration/pose_graph.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <stdexcept>

namespace nbv {
namespace {

// Left residual of T_a^-1 T_b against the measurement, small-angle log, scaled by sqrt(info).
struct RelativePoseCost {
    Eigen::Quaterniond q_measured;
    Eigen::Vector3d t_measured;
    Matrix6d sqrt_information;

    template <typename T>
    bool operator()(const T* qa_raw, const T* ta_raw, const T* qb_raw, const T* tb_raw,
                    T* residual_raw) const {
        const Eigen::Map<const Eigen::Quaternion<T>> qa(qa_raw), qb(qb_raw);
        const Eigen::Map<const Eigen::Matrix<T, 3, 1>> ta(ta_raw), tb(tb_raw);
        const Eigen::Quaternion<T> qa_inv = qa.conjugate();
        const Eigen::Quaternion<T> q_ab = qa_inv * qb;
        const Eigen::Matrix<T, 3, 1> t_ab = qa_inv * (tb - ta);
        // E = T_ab * M^-1: rotation q_ab * qm^-1, translation t_ab - R_E t_m.
        const Eigen::Quaternion<T> q_e = q_ab * q_measured.conjugate().cast<T>();
        const Eigen::Matrix<T, 3, 1> t_e = t_ab - q_e * t_measured.cast<T>();
        Eigen::Matrix<T, 6, 1> e;
        const T sign = q_e.w() < T(0) ? T(-1) : T(1);
        e.template head<3>() = T(2) * sign * q_e.vec();
        e.template tail<3>() = t_e;
        Eigen::Map<Eigen::Matrix<T, 6, 1>> residual(residual_raw);
        residual = sqrt_information.cast<T>() * e;
        return true;
    }
};

Matrix6d sqrt_information(const Matrix6d& information, double floor) {
    Matrix6d info = 0.5 * (information + information.transpose());
    info.diagonal().array() += floor;
    const Eigen::LLT<Matrix6d> llt(info);
    if (llt.info() != Eigen::Success) {
        throw std::invalid_argument("pose graph: a constraint's information is not positive definite");
    }
    return llt.matrixU();  // U^T U = info
}

Eigen::Isometry3d pose_of(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = t;
    return T;
}

}  // namespace

Eigen::Matrix<double, 6, 1> constraint_error(const PoseConstraint& c, const Eigen::Isometry3d& T_a,
                                             const Eigen::Isometry3d& T_b) {
    const RelativePoseCost cost{Eigen::Quaterniond(c.T_a_b.linear()), c.T_a_b.translation(),
                                Matrix6d::Identity()};
    const Eigen::Quaterniond qa(T_a.linear()), qb(T_b.linear());
    const Eigen::Vector3d ta = T_a.translation(), tb = T_b.translation();
    Eigen::Matrix<double, 6, 1> e;
    cost(qa.coeffs().data(), ta.data(), qb.coeffs().data(), tb.data(), e.data());
    return e;
}

PoseGraphResult optimise_pose_graph(const std::vector<Eigen::Isometry3d>& initial,
                                    const std::vector<PoseConstraint>& constraints,
                                    const PoseGraphParams& params) {
    const int n = static_cast<int>(initial.size());
    if (params.fixed_image < 0 || params.fixed_image >= n) {
        throw std::invalid_argument("pose graph: fixed_image is not one of the images");
    }
    if (!(params.outlier_chi2 >= 0) || params.max_rejections < 0) {
        throw std::invalid_argument("pose graph: outlier_chi2 and max_rejections must be >= 0");
    }
    std::vector<Eigen::Quaterniond> q(n);
    std::vector<Eigen::Vector3d> t(n);
    for (int i = 0; i < n; ++i) {
        q[i] = Eigen::Quaterniond(initial[i].linear()).normalized();
        t[i] = initial[i].translation();
    }
    for (const PoseConstraint& c : constraints) {
        if (c.a < 0 || c.b < 0 || c.a >= n || c.b >= n || c.a == c.b) {
            throw std::invalid_argument("pose graph: constraint between unknown images");
        }
    }
    const bool robust = params.outlier_chi2 > 0;
    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    ceres::CauchyLoss cauchy(std::sqrt(params.outlier_chi2));
    std::vector<Matrix6d> sqrt_info;
    for (const PoseConstraint& c : constraints) sqrt_info.push_back(sqrt_information(c.information, params.information_floor));
    std::vector<ceres::ResidualBlockId> blocks(constraints.size(), nullptr);
    const auto add_block = [&](std::size_t k) {
        const PoseConstraint& c = constraints[k];
        auto* cost = new ceres::AutoDiffCostFunction<RelativePoseCost, 6, 4, 3, 4, 3>(
            new RelativePoseCost{Eigen::Quaterniond(c.T_a_b.linear()).normalized(), c.T_a_b.translation(), sqrt_info[k]});
        const bool may_reject = robust && c.source != PoseConstraint::Source::Odometry;
        blocks[k] = problem.AddResidualBlock(cost, may_reject ? &cauchy : nullptr, q[c.a].coeffs().data(),
                                             t[c.a].data(), q[c.b].coeffs().data(), t[c.b].data());
    };
    for (std::size_t k = 0; k < constraints.size(); ++k) add_block(k);
    if (!constraints.empty()) {
        // One manifold shared by every rotation block, owned by the problem.
        ceres::Manifold* quaternion_manifold = new ceres::EigenQuaternionManifold;
        for (int i = 0; i < n; ++i) {
            if (problem.HasParameterBlock(q[i].coeffs().data())) {
                problem.SetManifold(q[i].coeffs().data(), quaternion_manifold);
            }
        }
    }
    const int f = params.fixed_image;
    if (problem.HasParameterBlock(q[f].coeffs().data())) {
        problem.SetParameterBlockConstant(q[f].coeffs().data());
        problem.SetParameterBlockConstant(t[f].data());
    }

    PoseGraphResult result;
    result.rejected.assign(constraints.size(), false);
    ceres::Solver::Options options;
    options.max_num_iterations = params.max_iterations;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    const auto chi2_of = [&](std::size_t k) {
        const PoseConstraint& c = constraints[k];
        const Eigen::Matrix<double, 6, 1> e =
            sqrt_info[k] * constraint_error(c, pose_of(q[c.a], t[c.a]), pose_of(q[c.b], t[c.b]));
        return e.squaredNorm();
    };
    bool first_solve = true;
    const auto solve = [&] {
        ceres::Solver::Summary summary;
        if (problem.NumResidualBlocks() > 0) ceres::Solve(options, &problem, &summary);
        result.converged = problem.NumResidualBlocks() == 0 || summary.termination_type == ceres::CONVERGENCE;
        if (first_solve) result.initial_cost = summary.initial_cost;
        first_solve = false;
        result.iterations += static_cast<int>(summary.iterations.size());
        result.final_cost = summary.final_cost;
        result.message = summary.message;
    };
    solve();
    for (int round = 0; robust && round < params.max_rejections; ++round) {
        // The worst remaining robust constraint, left out where the solution refutes it.
        int worst = -1;
        double worst_chi2 = params.outlier_chi2;
        for (std::size_t k = 0; k < constraints.size(); ++k) {
            if (result.rejected[k] || constraints[k].source == PoseConstraint::Source::Odometry) continue;
            const double chi2 = chi2_of(k);
            if (chi2 > worst_chi2) worst = static_cast<int>(k), worst_chi2 = chi2;
        }
        if (worst < 0) break;
        result.rejected[worst] = true;
        problem.RemoveResidualBlock(blocks[worst]);
        solve();
    }
    // A constraint left out while a worse one still bent the solution may agree with the final
    // one: it is taken back (once) and the graph solved again.
    bool readmitted = false;
    for (std::size_t k = 0; k < constraints.size(); ++k) {
        if (result.rejected[k] && chi2_of(k) <= params.outlier_chi2) {
            result.rejected[k] = false;
            add_block(k);
            readmitted = true;
        }
    }
    if (readmitted) solve();
    for (std::size_t k = 0; k < constraints.size(); ++k) result.chi2.push_back(chi2_of(k));
    for (int i = 0; i < n; ++i) result.T_map_scan.push_back(i == f ? initial[i] : pose_of(q[i], t[i]));
    return result;
}

}  // namespace nbv
