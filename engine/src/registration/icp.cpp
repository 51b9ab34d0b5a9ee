#include "nbv/engine/registration/icp.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "nbv/engine/math/parallel.hpp"
#include "icp_information.hpp"
#include "remission_gradients.hpp"
#include "fixed_text.hpp"

namespace nbv {
namespace {

struct LinearSystem {
    Matrix6d H = Matrix6d::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    Matrix6d unweighted_H = Matrix6d::Zero();  ///< geometry, without kernel weights
    Matrix6d remission_H = Matrix6d::Zero();    ///< the remission term's, weighted, no kernel
    double remission_sum_sq = 0.0;              ///< of the remission residuals
    double sum_sq = 0.0;
    int pairs = 0;
    std::vector<float> residuals;  ///< of each pair, when evaluating

    /// The pairs' information without kernel weights: geometry plus remission.
    Matrix6d information() const { return unweighted_H + remission_H; }

    void add(const LinearSystem& o) {
        H += o.H, g += o.g, unweighted_H += o.unweighted_H, remission_H += o.remission_H;
        sum_sq += o.sum_sq, pairs += o.pairs, remission_sum_sq += o.remission_sum_sq;
        residuals.insert(residuals.end(), o.residuals.begin(), o.residuals.end());
    }
};

constexpr int kChunks = 8;  // fixed, so that sums do not depend on the thread count

// What a level's pairing and linearisation use.
struct LevelTerms {
    std::size_t level = 0;
    double radius_m = 0.0;        ///< pairs within
    double kernel_scale_m = 0.0;  ///< Cauchy kernel width; 0: none
    double remission_weight = 0.0;
    SurfelWeighting weighting = SurfelWeighting::PointCount;
};

double search_factor(const IcpParams& p, std::size_t level) {
    return level == 0 ? p.search_radius_factor : p.refine_search_radius_factor;
}

LevelTerms level_terms(const IcpParams& p, std::size_t level) {
    const bool finest = level + 1 == p.voxel_sizes_m.size();
    const double voxel = p.voxel_sizes_m[level];
    return {level, voxel * search_factor(p, level), p.kernel_scale_voxels * voxel,
            finest ? p.finest_remission_residual_weight : p.remission_residual_weight,
            finest ? p.finest_weighting : SurfelWeighting::PointCount};
}

// A pair's weight before the robust kernel, from the raw point counts of its two surfels.
double pair_weight(SurfelWeighting weighting, double source_count, double target_count) {
    if (weighting == SurfelWeighting::PointCount) return source_count;
    // The residual of two means of n_p and n_q points with the same noise has variance
    // sigma^2 (1/n_p + 1/n_q); its inverse, sigma^2 dropped (it scales every pair alike).
    return source_count * target_count / (source_count + target_count);
}

// Pairing and linearisation of the source surfels [begin, end) at a level. The target is sorted
// by the hash's cells, so a cell's surfels are contiguous.
LinearSystem linearise_range(const RegistrationTarget& model, const SurfelCloud& source,
                             const Eigen::Isometry3d& T, const LevelTerms& terms,
                             const IcpParams& params, bool evaluate, std::size_t begin,
                             std::size_t end) {
    const SurfelCloud& target = model.levels[terms.level];
    const VoxelHash& hash = model.hashes[terms.level];
    const std::vector<Eigen::Vector3f>& gradients = model.remission_gradients[terms.level];
    const double radius = terms.radius_m, kernel_scale = terms.kernel_scale_m;
    const double remission_weight = terms.remission_weight;
    LinearSystem sys;
    const Eigen::Isometry3f Tf = T.cast<float>();
    const float radius_sq = static_cast<float>(radius * radius);
    const float min_cos = static_cast<float>(std::cos(params.max_normal_angle_rad));
    const float lr = static_cast<float>(params.lambda_remission_m2);
    const float lc = static_cast<float>(params.lambda_color_m2);
    const bool plane = params.metric == IcpMetric::PointToPlane;
    NearCellCache near(hash);  // neighbouring source surfels mostly share a cell
    for (std::size_t i = begin; i < end; ++i) {
        const Eigen::Vector3f p = Tf * source.points[i];
        const Eigen::Vector3f np = Tf.linear() * source.normals[i];
        int best = -1;
        float best_cost = std::numeric_limits<float>::max();
        const auto [ranges, cells] = near.ranges(p);
        for (int k = 0; k < cells; ++k) {
            for (std::uint32_t j = ranges[k].begin; j < ranges[k].end; ++j) {
                const float d_sq = (target.points[j] - p).squaredNorm();
                if (d_sq > radius_sq || (plane && target.normals[j].dot(np) < min_cos)) continue;
                const float dr = source.remission[i] - target.remission[j];
                float cost = d_sq + lr * dr * dr;
                if (lc > 0) cost += lc * (source.color[i] - target.color[j]).squaredNorm();
                if (cost < best_cost) best_cost = cost, best = static_cast<int>(j);
            }
        }
        if (best < 0) continue;
        const Eigen::Vector3d q = target.points[best].cast<double>();
        const Eigen::Vector3d pd = p.cast<double>();
        const double pw = pair_weight(terms.weighting, source.weight[i], target.weight[best]);
        ++sys.pairs;
        if (!plane) {
            // Three residuals T p - q; d (T p) / d (rotation, translation) = [-[p]x, I].
            const Eigen::Vector3d r = pd - q;
            Eigen::Matrix<double, 3, 6> J;
            J << 0, pd.z(), -pd.y(), 1, 0, 0,  //
                -pd.z(), 0, pd.x(), 0, 1, 0,   //
                pd.y(), -pd.x(), 0, 0, 0, 1;
            const double u = kernel_scale > 0 ? r.norm() / kernel_scale : 0.0;
            const double w = pw / (1.0 + u * u);
            sys.H += w * J.transpose() * J;
            sys.g += w * J.transpose() * r;
            sys.unweighted_H += J.transpose() * J;
            if (evaluate) sys.sum_sq += r.squaredNorm(), sys.residuals.push_back(static_cast<float>(r.norm()));
            continue;
        }
        const Eigen::Vector3d n = target.normals[best].cast<double>();
        const double r = n.dot(pd - q);
        Eigen::Matrix<double, 6, 1> J;
        J << pd.cross(n), n;  // d r / d (rotation, translation), left perturbation
        const double u = kernel_scale > 0 ? r / kernel_scale : 0.0;
        const double w = pw / (1.0 + u * u);  // Cauchy
        sys.H += w * J * J.transpose();
        sys.g += w * r * J;
        sys.unweighted_H += J * J.transpose();
        if (evaluate) sys.sum_sq += r * r, sys.residuals.push_back(static_cast<float>(std::abs(r)));
        if (remission_weight > 0) {
            // Remission predicted at p from the target's tangent-plane gradient.
            const Eigen::Vector3d d = gradients[best].cast<double>();
            const double e = source.remission[i] - target.remission[best] - d.dot(pd - q);
            Eigen::Matrix<double, 6, 1> Jc;
            Jc << d.cross(pd), -d;
            const double uc = e / 0.1;
            const double wc = remission_weight * pw / (1.0 + uc * uc);
            sys.H += wc * Jc * Jc.transpose();
            // At the nominal weight: the information the remission holds, for the check (by point
            // counts whatever the weighting: min_information was measured so).
            sys.remission_H += params.remission_residual_weight * source.weight[i] * Jc * Jc.transpose();
            if (evaluate) sys.remission_sum_sq += e * e;
            sys.g += wc * e * Jc;
        }
    }
    return sys;
}

// One pass of pairing and linearisation at a level, over all source surfels.
LinearSystem linearise(const RegistrationTarget& model, const SurfelCloud& source,
                       const Eigen::Isometry3d& T, const LevelTerms& terms, const IcpParams& params,
                       bool evaluate = false) {
    LinearSystem parts[kChunks];
    parallel_chunks(source.size(), kChunks, params.threads, [&](int c, std::size_t b, std::size_t e) {
        parts[c] = linearise_range(model, source, T, terms, params, evaluate, b, e);
    });
    LinearSystem sys;
    for (const LinearSystem& part : parts) sys.add(part);
    return sys;
}

Eigen::Isometry3d exp_left(const Eigen::Matrix<double, 6, 1>& delta) {
    Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d w = delta.head<3>();
    const double angle = w.norm();
    if (angle > 1e-12) D.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
    D.translation() = delta.tail<3>();
    return D;
}

// The noise taken for a cloud whose noise is unknown: below any range sensor's.
constexpr double kMinNoiseM = 1e-3;

void validate(const IcpParams& p) {
    if (!(p.max_rms_noise_ratio > 0)) throw std::invalid_argument("icp: max_rms_noise_ratio must be positive");
    if (p.voxel_sizes_m.empty()) throw std::invalid_argument("icp: voxel_sizes_m is empty");
    for (double v : p.voxel_sizes_m) {
        if (!(v > 0)) throw std::invalid_argument("icp: voxel sizes must be positive");
    }
    if (p.first_level < 0 || p.first_level >= static_cast<int>(p.voxel_sizes_m.size())) {
        throw std::invalid_argument("icp: first_level must name one of the voxel sizes");
    }
    if (!(p.remission_gradient_min_f >= 0)) {
        throw std::invalid_argument("icp: remission_gradient_min_f must be >= 0 (0: off)");
    }
    if (!(p.remission_noise_quantile > 0 && p.remission_noise_quantile < 1)) {
        throw std::invalid_argument("icp: remission_noise_quantile must lie in (0, 1)");
    }
    if (!(p.search_radius_factor > 0) || !(p.refine_search_radius_factor > 0) ||
        p.max_iterations_per_level < 1) {
        throw std::invalid_argument("icp: search_radius_factor and iterations must be positive");
    }
}

// The result measured at the finest level with pairs within the inlier distance (two finest
// voxels unless set), and accepted or rejected with the first reason that holds.
void judge(const RegistrationTarget& target, const SurfelCloud& source, const IcpParams& params,
           const Eigen::MatrixXd& motions, bool finest_converged, double last_step_m, double last_step_rad,
           IcpResult& result) {
    LevelTerms evaluation = level_terms(params, params.voxel_sizes_m.size() - 1);
    evaluation.radius_m = params.inlier_distance_m > 0 ? params.inlier_distance_m : 2.0 * params.voxel_sizes_m.back();
    LinearSystem last = linearise(target, source, result.T_target_source, evaluation, params, /*evaluate=*/true);
    result.inliers = last.pairs;
    result.overlap = static_cast<double>(last.pairs) / source.size();
    result.rms_m = last.pairs ? std::sqrt(last.sum_sq / last.pairs) : 0.0;
    result.remission_rms = last.pairs ? std::sqrt(last.remission_sum_sq / last.pairs) : 0.0;
    result.residuals_m = std::move(last.residuals);
    const double noise_t = std::max(target.levels.back().noise_m, kMinNoiseM);
    const double noise_s = std::max(source.noise_m, kMinNoiseM);
    result.noise_m = std::hypot(noise_t, noise_s);
    const double sigma_sq = std::max(result.rms_m * result.rms_m, 1e-8);
    result.information = last.unweighted_H / sigma_sq;

    std::ostringstream why;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
        reduced_information(last.information(), last.pairs, source, result.T_target_source, motions).info);
    result.rejection = Rejection::None;
    if (!finest_converged) {
        result.rejection = Rejection::NotConverged;
        why << "did not converge in " << params.max_iterations_per_level
            << " iterations at the finest level (last step " << fixed(last_step_m * 1000.0, 2) << " mm, "
            << fixed(last_step_rad * 180.0 / M_PI, 4) << " deg)";
    } else if (result.overlap < params.min_overlap) {
        result.rejection = Rejection::TooLittleOverlap;
        why << "too little overlap: " << fixed(result.overlap, 3) << " < " << params.min_overlap;
    } else if (result.rms_m > params.max_rms_noise_ratio * result.noise_m) {
        result.rejection = Rejection::ResidualTooLarge;
        why << "residual too large: rms " << fixed(result.rms_m, 4) << " m > " << params.max_rms_noise_ratio
            << " x the clouds' noise " << fixed(result.noise_m, 4) << " m";
    } else if (eig.eigenvalues().minCoeff() < params.min_information) {
        int degenerate = 0;
        const double floor = params.keep_guess_in_degenerate_directions ? params.degenerate_direction_information : params.min_information;
        for (int k = 0; k < eig.eigenvalues().size(); ++k) degenerate += eig.eigenvalues()[k] < floor;
        result.degenerate_directions = degenerate;
        if (!params.keep_guess_in_degenerate_directions || degenerate > params.max_degenerate_directions) {
            result.rejection = Rejection::Degenerate;
            why << "degenerate geometry: smallest normalised information " << eig.eigenvalues().minCoeff();
            if (params.keep_guess_in_degenerate_directions) why << " in " << degenerate << " directions";
        }
    } else {
        result.degenerate_directions = 0;
    }
    result.failure = why.str();
}

}  // namespace

RegistrationTarget prepare_target(const SurfelCloud& cloud, const IcpParams& params) {
    validate(params);
    RegistrationTarget target;
    const std::vector<SurfelCloud> pyramid = prepare_source(cloud, params);
    for (std::size_t level = 0; level < params.voxel_sizes_m.size(); ++level) {
        const double voxel = params.voxel_sizes_m[level];
        const SurfelCloud& averaged = pyramid[level];
        const VoxelHash unordered(averaged.points, voxel * search_factor(params, level));
        // Sorted by the hash's cells, so that a cell's surfels lie together in memory.
        SurfelCloud sorted;
        sorted.reserve(averaged.size());
        sorted.noise_m = averaged.noise_m;
        for (std::uint32_t i : unordered.order()) {
            sorted.push_back(averaged.points[i], averaged.normals[i], averaged.remission[i],
                             averaged.color[i], averaged.weight[i]);
        }
        target.levels.push_back(std::move(sorted));
        target.hashes.emplace_back(target.levels.back().points, unordered.cell_m());
        if (!target.hashes.back().is_identity_order()) throw std::logic_error("icp: target not in cell order");
        target.remission_gradients.push_back(
            params.remission_residual_weight > 0
                ? remission_gradients(target.levels.back(), target.hashes.back(), 2.0 * voxel,
                                      params.remission_gradient_min_f, params.remission_noise_quantile,
                                      params.threads)
                : std::vector<Eigen::Vector3f>(target.levels.back().size(), Eigen::Vector3f::Zero()));
    }
    return target;
}

std::vector<SurfelCloud> prepare_source(const SurfelCloud& cloud, const IcpParams& params) {
    validate(params);
    // Each level from the next finer one where the grids nest (a coarser voxel an integer
    // multiple of the finer one): the weighted means of the means are the means of the points.
    const std::size_t n = params.voxel_sizes_m.size();
    std::vector<SurfelCloud> levels(n);
    for (std::size_t k = n; k-- > 0;) {
        const double voxel = params.voxel_sizes_m[k];
        const bool nests = k + 1 < n && [&] {
            const double ratio = voxel / params.voxel_sizes_m[k + 1];
            return ratio > 1.5 && std::abs(ratio - std::round(ratio)) < 1e-9;
        }();
        levels[k] = voxel_downsample(nests ? levels[k + 1] : cloud, voxel);
    }
    return levels;
}

IcpResult register_icp(const RegistrationTarget& target, const std::vector<SurfelCloud>& source,
                       const Eigen::Isometry3d& guess, const IcpParams& params) {
    validate(params);
    if (target.levels.size() != params.voxel_sizes_m.size() ||
        source.size() != params.voxel_sizes_m.size()) {
        throw std::invalid_argument("icp: target and source were prepared with other parameters");
    }
    IcpResult result;
    result.T_target_source = guess;
    if (target.levels.back().empty() || source.back().empty()) {
        result.rejection = Rejection::EmptyCloud;
        result.failure = "empty cloud";
        return result;
    }
    bool finest_converged = false;
    double last_step_m = 0.0, last_step_rad = 0.0;
    const Eigen::MatrixXd motions = motion_basis(params);
    LinearSystem last;
    const auto run_level = [&](std::size_t level) {
        const LevelTerms terms = level_terms(params, level);
        Eigen::MatrixXd directions;
        for (int it = 0; it < params.max_iterations_per_level; ++it) {
            last = linearise(target, source[level], result.T_target_source, terms, params);
            ++result.iterations;
            if (last.pairs < 6) return false;
            Eigen::Matrix<double, 6, 1> delta;
            if (params.keep_guess_in_degenerate_directions) {
                // The constrained directions are decided once per level, so that the steps
                // settle instead of switching subspaces.
                if (it == 0) {
                    directions = constrained_directions(last.information(), last.pairs, source[level],
                                                        result.T_target_source,
                                                        params.degenerate_direction_information, motions);
                }
                delta = constrained_step(last.H, last.g, directions);
            } else {
                delta = constrained_step(last.H, last.g, motions);
            }
            if (!delta.allFinite()) return false;
            result.T_target_source = exp_left(delta) * result.T_target_source;
            last_step_m = delta.tail<3>().norm(), last_step_rad = delta.head<3>().norm();
            if (delta.tail<3>().norm() < params.converged_translation_m &&
                delta.head<3>().norm() < params.converged_rotation_rad) {
                return true;
            }
        }
        return false;
    };
    for (std::size_t level = static_cast<std::size_t>(params.first_level); level < params.voxel_sizes_m.size(); ++level) {
        finest_converged = run_level(level);
    }
    if (params.keep_guess_in_degenerate_directions) {
        // Coarse levels may have moved the image along directions the finest level does not
        // constrain (a corridor's axis looks constrained in 0.4 m voxels): those parts of the
        // correction go back to the guess, and the finest level runs again from there.
        const std::size_t fine_level = params.voxel_sizes_m.size() - 1;
        const LinearSystem at = linearise(target, source[fine_level], result.T_target_source,
                                          level_terms(params, fine_level), params);
        const Eigen::MatrixXd B = constrained_directions(at.information(), at.pairs, source[fine_level],
                                                         result.T_target_source,
                                                         params.degenerate_direction_information, motions);
        if (at.pairs >= 6 && B.cols() > 0 && B.cols() < motions.cols()) {
            const Eigen::Isometry3d C = result.T_target_source * guess.inverse();
            const Eigen::AngleAxisd aa(C.linear());
            Eigen::Matrix<double, 6, 1> d;
            d << aa.angle() * aa.axis(), C.translation();
            const Matrix6d M_inv = scale_free_basis(source[fine_level], result.T_target_source).inverse();
            // The correction's part in the constrained directions (orthogonal projection in the
            // scale-free metric, where B's columns are orthonormal).
            const Eigen::Matrix<double, 6, 1> kept = B * (B.transpose() * M_inv.transpose() * M_inv * d);
            result.T_target_source = exp_left(kept) * guess;
            finest_converged = run_level(fine_level);
        }
    }
    judge(target, source.back(), params, motions, finest_converged, last_step_m, last_step_rad, result);
    return result;
}

const char* to_string(Rejection rejection) {
    switch (rejection) {
        case Rejection::None: return "none";
        case Rejection::EmptyCloud: return "empty_cloud";
        case Rejection::NotConverged: return "not_converged";
        case Rejection::TooLittleOverlap: return "too_little_overlap";
        case Rejection::ResidualTooLarge: return "residual_too_large";
        case Rejection::Degenerate: return "degenerate";
        case Rejection::Tilted: return "tilted";
        case Rejection::CorrectionTooLarge: return "correction_too_large";
        case Rejection::CorrectionImprobable: return "correction_improbable";
        case Rejection::SeenThrough: return "seen_through";
    }
    return "unknown";
}

IcpResult register_icp(const SurfelCloud& target, const SurfelCloud& source,
                       const Eigen::Isometry3d& guess, const IcpParams& params) {
    return register_icp(prepare_target(target, params), prepare_source(source, params), guess,
                        params);
}

}  // namespace nbv
