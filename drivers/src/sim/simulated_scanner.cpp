#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <limits>

#include "nbv/engine/math/random.hpp"
#include "sim_state.hpp"

namespace nbv::drivers {
namespace {

constexpr std::uint8_t kMixedOffBothSurfaces = 1;
constexpr std::uint8_t kMixedNearASurface = 2;
constexpr float kNoHit = std::numeric_limits<float>::infinity();

// Ray against an axis-aligned box (slab method); +inf when missed.
float intersect_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const AxisBox& box) {
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
        if (std::abs(dir[k]) < 1e-12) {
            if (origin[k] < box.min[k] || origin[k] > box.max[k]) return kNoHit;
            continue;
        }
        double a = (box.min[k] - origin[k]) / dir[k], b = (box.max[k] - origin[k]) / dir[k];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a), t1 = std::min(t1, b);
        if (t0 > t1) return kNoHit;
    }
    return static_cast<float>(t0);
}

struct BeamReturn {
    float range = kNoHit;
    float remission = 0.0f;
};

}  // namespace

Acquisition SimulatedScanner::acquire() {
    const SimScannerConfig& cfg = s_.config.scanner;
    Acquisition out;
    if (s_.interrupted) {
        out.status = DeviceStatus::Interrupted;
        out.detail = "interrupted before the image began";
        return out;
    }
    if (const SimFault* fault = SimulatedRobot::State::fault_at(cfg.faults, s_.images_taken)) {
        ++s_.images_taken;
        // A timeout costs the time waited for the answer; a lost device answers nothing at once.
        if (fault->status == DeviceStatus::Timeout) s_.clock_s += cfg.image_duration_s * s_.pass(cfg.image_duration_s);
        out.status = fault->status;
        out.detail = std::string("the scanner: ") + to_string(fault->status) + " (simulated fault)";
        return out;
    }
    const auto began = std::chrono::steady_clock::now();
    const RosiGeometry& geometry = cfg.geometry;
    DepthImage image = DepthImage::empty(geometry);
    s_.last_mixed.assign(image.size(), 0);
    const Eigen::Isometry3d T_robot_scanner = s_.robot.T_robot_scanner;
    const Eigen::Isometry3d T_world_scanner = s_.T_world_robot() * T_robot_scanner;
    const Eigen::Vector3f origin = T_world_scanner.translation().cast<float>();
    const Eigen::Matrix3d R_world_scanner = T_world_scanner.linear();
    const float max_range = static_cast<float>(geometry.max_range_m);
    const std::uint64_t image_number = s_.images_taken++;

    auto beam = [&](double alpha, double beta) {
        const Eigen::Vector3d dir_scanner = rosi_direction(alpha, beta);
        BeamReturn out;
        if (auto hit = s_.caster.cast(origin, (R_world_scanner * dir_scanner).cast<float>(),
                                      max_range)) {
            out.range = hit->distance_m;
            out.remission = s_.caster.remission(*hit);
        }
        const Eigen::Vector3d dir_robot = T_robot_scanner.linear() * dir_scanner;
        for (const AxisBox& box : s_.robot.body_robot) {
            const float t = intersect_box(T_robot_scanner.translation(), dir_robot, box);
            if (t < out.range && t <= max_range) out = {t, cfg.body_remission};
        }
        return out;
    };

    tbb::parallel_for(tbb::blocked_range<int>(0, image.rows), [&](const tbb::blocked_range<int>& r) {
        for (int row = r.begin(); row != r.end(); ++row) {
            Rng rng(s_.config.seed, stream_id(RandomStream::Scanner, image_number, row));
            for (int col = 0; col < image.cols; ++col) {
                const int i = image.index(row, col);
                const double alpha = image.alpha_rad[i], beta = image.beta_rad[i];
                const BeamReturn centre = beam(alpha, beta);
                if (centre.range == kNoHit) continue;  // stays NoReturn: unreflected
                float range = centre.range;
                // The spot's two sides along the line: where they see different surfaces the
                // echo mixes them (paper: "reflected by two objects").
                const BeamReturn lo = beam(alpha - cfg.beam_footprint_rad / 2, beta);
                const BeamReturn hi = beam(alpha + cfg.beam_footprint_rad / 2, beta);
                if (lo.range != kNoHit && hi.range != kNoHit) {
                    const float near = std::min({lo.range, hi.range, centre.range});
                    const float far = std::max({lo.range, hi.range, centre.range});
                    if (far - near > cfg.mixed_min_gap_m) {
                        range = near + static_cast<float>(rng.uniform()) * (far - near);
                        const bool off_both = range - near > cfg.mixed_min_gap_m &&
                                              far - range > cfg.mixed_min_gap_m;
                        s_.last_mixed[i] = off_both ? kMixedOffBothSurfaces : kMixedNearASurface;
                    }
                }
                image.range_m[i] = range + static_cast<float>(rng.normal() * cfg.range_noise_sigma_m);
                image.remission[i] = std::clamp(
                    centre.remission + static_cast<float>(rng.normal() * cfg.remission_noise_sigma),
                    0.0f, 1.0f);
                image.status[i] = PointStatus::Valid;
            }
        }
    });
    // The image takes its time (SimulationConfig::pace); an interrupt within it discards it.
    const double done = s_.pass(cfg.image_duration_s,
                                std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count());
    s_.clock_s += cfg.image_duration_s * done;
    if (done < 1.0) {
        out.status = DeviceStatus::Interrupted;
        out.detail = "interrupted during the image: discarded";
        return out;
    }
    image.stamp_s = s_.clock_s;
    out.image = std::move(image);
    return out;
}

}  // namespace nbv::drivers
