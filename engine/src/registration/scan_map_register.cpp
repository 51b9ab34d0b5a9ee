// Registering one image against the map's model (ScanMap): the starts tried (headings across
// the guess's uncertainty, the pyramid with and without its coarsest level, shifted guesses),
// the choice among accepted results by their support at the data's noise, and the second tries
// of flagged images. What a result must satisfy is in scan_map_judge.cpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "nbv/engine/math/median.hpp"
#include "nbv/engine/registration/scan_map.hpp"

namespace nbv {
namespace {

// A result supports a surfel whose residual lies within this many sigmas of the data's noise.
constexpr double kSupportSigmas = 3.0;
// The noise is no less than this (the simulator's noise-free images).
constexpr double kMinNoiseM = 0.001;

/// 1.4826 x the median absolute residual: the sigma of Gaussian noise, robust to the outliers.
double robust_sigma(const std::vector<float>& residuals) {
    if (residuals.empty()) return std::numeric_limits<double>::infinity();
    return 1.4826 * static_cast<double>(upper_median(residuals));
}

}  // namespace

void ScanMap::register_scan(MappedScan& scan, int index, const std::optional<CorrectionLimit>& limit) const {
    const Eigen::Isometry3d guess = scan.T_map_scan;
    scan.model_images = overlapping(guess, index);
    // Without an overlapping image, the nearest one is the model (the guess may be far off).
    if (scan.model_images.empty()) scan.model_images = {index > 0 ? index - 1 : 1};
    const RegistrationTarget target = prepare_target(merged(scan.model_images), params_.icp);
    const std::vector<SurfelCloud> source = prepare_source(scan.cloud, params_.icp);
    std::vector<FreeSpaceReference> references;
    if (params_.check_free_space) {
        for (int m : scan.model_images) references.push_back({&scans_.at(m).ranges, scans_.at(m).T_map_scan});
    }

    struct Attempt {
        IcpResult result;
        FreeSpaceViolation free_space;
    };
    // The pyramid without its coarsest level, for a second try (below).
    const bool has_finer = params_.icp.voxel_sizes_m.size() > 1;
    IcpParams finer_params = params_.icp;
    finer_params.first_level = 1;
    // One registration from `start`, judged by the limit and the model's seen-through space.
    const auto attempt = [&](const Eigen::Isometry3d& start, bool finer) {
        Attempt a{register_icp(target, source, start, finer ? finer_params : params_.icp), {}};
        judge(a.result, a.free_space, scan.cloud, guess, limit, references);
        return a;
    };
    std::optional<Attempt> first;
    std::vector<Attempt> accepted;
    bool rejected_by_free_space = false;
    // The best result only the covariance's bound refused: a hypothesis a later image may
    // confirm. Not one beyond the norm bounds: metres from the estimate, in a long corridor, two
    // neighbouring images converge together a repeat of the doors away (suite worlds 17, 27, 29).
    std::optional<IcpResult> by_limit;
    const auto consider = [&](Attempt a) {
        rejected_by_free_space |= !a.result.accepted() && a.free_space.checked > 0;
        const Rejection why = a.result.rejection;
        if (why == Rejection::CorrectionImprobable &&
            (!by_limit || a.result.rms_m < by_limit->rms_m)) {
            by_limit = a.result;
        }
        if (!first) first = a;
        if (a.result.accepted()) accepted.push_back(std::move(a));
    };

    // Where the guess's heading is uncertain by more than a hypothesis step, the registration
    // starts from headings across that uncertainty (about the scanner, around the vertical).
    std::vector<double> yaws = {0.0};
    if (limit && params_.yaw_hypothesis_step_rad > 0) {
        const double range = std::min(limit->rotation_rad, params_.max_yaw_hypothesis_rad);
        for (double a = params_.yaw_hypothesis_step_rad; a <= range + 1e-9; a += params_.yaw_hypothesis_step_rad) {
            yaws.push_back(a), yaws.push_back(-a);
        }
    }
    const auto from_yaws = [&](bool finer) {
        for (double yaw : yaws) {
            Eigen::Isometry3d start = guess;
            start.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * guess.linear();
            consider(attempt(start, finer));
        }
    };
    // The coarsest level's contours serve guesses that are far off; where the guess is known
    // to be closer than that level's voxel, they only add wrong minima: in 0.4 m voxels a
    // door's jambs blur, and through a door the image slides along the wall (Freiburg 52: 0.28
    // m, from a guess 5 cm off). Such a guess starts one level finer.
    const bool close_guess = params_.start_at_uncertainty_level && limit && has_finer &&
                             limit->translation_m < params_.icp.voxel_sizes_m.front();
    from_yaws(close_guess);
    // The coarsest level also blurs what holds a corridor's axis: from the guess, once more
    // without it (only where the guess's uncertainty is known, so the choice below applies).
    if (limit && has_finer && !close_guess && params_.overlap_tie > 0) consider(attempt(guess, true));
    // A result the free space or the limit refutes is a wrong minimum: again with the other
    // pyramid (from a heading 6.6 deg off, a corridor image slid 2.5 m along the corridor at
    // every heading with the coarsest level), then, where the free space refuted it, from
    // guesses shifted across the translation's uncertainty.
    if (accepted.empty() && has_finer) from_yaws(!close_guess);
    if (accepted.empty() && rejected_by_free_space && limit && params_.translation_hypothesis_share > 0) {
        const double step = params_.translation_hypothesis_share * limit->translation_m;
        for (int k = 0; k < 8; ++k) {
            const double a = k * M_PI / 4.0;
            Eigen::Isometry3d start = guess;
            start.translation() += step * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
            consider(attempt(start, false));
        }
    }
    // Support at the data's own noise: the share of the image's surfels whose residual lies
    // within kSupportSigmas of the noise, the robust sigma of the best-fitting accepted result.
    // Counted within the pairing radius (two voxels), a start 2.6 deg off in a corridor (rms 2.6
    // cm) was as well supported as the true one (rms 0.4 cm) and was taken.
    double noise_m = std::numeric_limits<double>::infinity();
    for (const Attempt& a : accepted) noise_m = std::min(noise_m, robust_sigma(a.result.residuals_m));
    noise_m = std::max(noise_m, kMinNoiseM);
    const double source_size = static_cast<double>(std::max<std::size_t>(1, source.back().size()));
    const auto support = [&](const IcpResult& r) {
        const float within = static_cast<float>(kSupportSigmas * noise_m);
        return static_cast<double>(std::count_if(r.residuals_m.begin(), r.residuals_m.end(),
                                                 [&](float e) { return e <= within; })) / source_size;
    };
    std::vector<double> supports;
    for (const Attempt& a : accepted) supports.push_back(support(a.result));
    std::size_t best = accepted.size();
    for (std::size_t k = 0; k < accepted.size(); ++k) {
        // Most support, then least rms.
        if (best == accepted.size() || supports[k] > supports[best] + 1e-3 ||
            (std::abs(supports[k] - supports[best]) <= 1e-3 && accepted[k].result.rms_m < accepted[best].result.rms_m)) {
            best = k;
        }
    }
    if (best < accepted.size() && limit && params_.overlap_tie > 0) {
        // Results about as well supported as the best: the one that corrects the guess least,
        // measured against the limit, the guess's own uncertainty.
        const auto correction = [&](const IcpResult& r) {
            const Eigen::Isometry3d c = guess.inverse() * r.T_target_source;
            return c.translation().norm() / std::max(limit->translation_m, 1e-9) +
                   Eigen::AngleAxisd(c.linear()).angle() / std::max(limit->rotation_rad, 1e-9);
        };
        // Only among results turned alike: the bias is along the axis, and where results differ
        // in rotation the support is what tells them apart.
        const double floor = supports[best] - params_.overlap_tie;
        const Eigen::Matrix3d best_rotation = accepted[best].result.T_target_source.linear();
        std::size_t nearest = best;
        for (std::size_t k = 0; k < accepted.size(); ++k) {
            const IcpResult& r = accepted[k].result;
            const double apart = Eigen::AngleAxisd(best_rotation.transpose() * r.T_target_source.linear()).angle();
            if (supports[k] >= floor && apart <= params_.tie_rotation_rad &&
                correction(r) < correction(accepted[nearest].result)) {
                nearest = k;
            }
        }
        best = nearest;
    }
    const Attempt& chosen = best < accepted.size() ? accepted[best] : *first;
    scan.registration = chosen.result;
    // The residuals served the choice; kept with every image they would add a tenth to the map's
    // memory (a float per pair against about eleven per surfel).
    scan.registration.residuals_m = {};
    if (params_.inject_fault && scan.registration.accepted()) params_.inject_fault(index, scan.registration);
    scan.free_space = chosen.free_space;
    scan.registered = scan.registration.accepted();
    scan.failure = scan.registration.failure;
    scan.refused_by_limit.reset();
    if (!scan.registered && by_limit) scan.refused_by_limit = by_limit->T_target_source;
    if (scan.registered) scan.T_map_scan = scan.registration.T_target_source;
}

bool ScanMap::retry_registration(int index, const std::optional<CorrectionLimit>& limit, bool refine) {
    MappedScan& scan = scans_.at(index);
    if (scan.registered && !refine) return true;
    MappedScan attempt = registered_from(index, scan.T_map_scan, limit);
    if (!attempt.registered) {
        if (!scan.registered) {  // why it failed this time
            scan.failure = attempt.failure;
            scan.registration.rejection = attempt.registration.rejection;
            scan.refused_by_limit = attempt.refused_by_limit;
        }
        return false;
    }
    accept_registration(index, std::move(attempt));
    return true;
}

MappedScan ScanMap::registered_from(int index, const Eigen::Isometry3d& start,
                                    const std::optional<CorrectionLimit>& limit) const {
    MappedScan attempt = scans_.at(index);
    attempt.T_map_scan = start;
    register_scan(attempt, index, limit);
    return attempt;
}

void ScanMap::accept_registration(int index, MappedScan registered) {
    if (!registered.registered) throw std::invalid_argument("scan map: accept_registration needs a registered image");
    MappedScan& scan = scans_.at(index);
    scan = std::move(registered);
    constraints_.push_back(constraint_to_model(scan, index));
    ++revision_;
}

std::vector<ScanMap::SecondTry> ScanMap::retry_skipped(int index, const std::function<double(int)>& share) {
    std::vector<SecondTry> tries;
    const MappedScan& found = scans_.at(index);
    if (!found.registered || index == 0) return tries;
    const int last = last_registered_before(index);
    // The error found, about the guess's position p: turned there, then shifted.
    const Eigen::Isometry3d error = found.T_map_scan * found.T_map_scan_guess.inverse();
    const Eigen::AngleAxisd turn(error.linear());
    const Eigen::Vector3d p = found.T_map_scan_guess.translation(), shift = error * p - p;
    for (int i = last + 1; i < index; ++i) {
        const double f = std::clamp(share(i), 0.0, 1.0);
        Eigen::Isometry3d part = Eigen::Isometry3d::Identity();
        part.linear() = Eigen::AngleAxisd(f * turn.angle(), turn.axis()).toRotationMatrix();
        part.translation() = p + f * shift - part.linear() * p;
        const Eigen::Isometry3d before = scans_[i].T_map_scan;
        scans_[i].T_map_scan = part * before;
        ++revision_;
        SecondTry t;
        t.index = i;
        t.registered = retry_registration(i, scans_[i].limit);
        t.moved_m = (scans_[i].T_map_scan.translation() - before.translation()).norm();
        tries.push_back(t);
    }
    return tries;
}

}  // namespace nbv
