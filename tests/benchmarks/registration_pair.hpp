#pragma once
// The registration benchmarks' pair, shared by ours and the peers: two simulated depth images in
// room A of the built-in building, 0.3 m and 10 deg apart, 1 cm range noise, triangulated and
// colored by our pipeline.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <optional>
#include <vector>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/registration/icp.hpp"
#include "test_worlds.hpp"

namespace nbv::benchmarks {

struct Pair {
    ScanMesh target, source;
    Eigen::Isometry3d truth;  ///< T_target_source
};

/// The pair with the sensor noise of `seed` (the simulator's default seed unless given).
inline Pair simulate_pair(std::optional<std::uint64_t> seed = std::nullopt) {
    static const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
    const RobotDescription robot;
    drivers::SimulationConfig config;
    if (seed) config.seed = *seed;
    auto take = [&](const Pose2& pose) {
        drivers::SimulatedRobot sim(world, pose, robot, config);
        return process_depth_image(sim.scanner().acquire().image, sim.camera().capture(), robot).mesh;
    };
    const Pose2 a{2.0, 3.3, 0.5}, b{2.3, 3.3, 0.5 + deg_to_rad(10)};
    const Eigen::Isometry3d T_a = a.to_isometry() * robot.T_robot_scanner;
    const Eigen::Isometry3d T_b = b.to_isometry() * robot.T_robot_scanner;
    return Pair{take(a), take(b), T_a.inverse() * T_b};
}

inline const Pair& pair() {
    static const Pair p = simulate_pair();
    return p;
}

/// The same places with other noise: the errors here are at the noise's level, so one pair
/// does not rank two methods.
inline const std::vector<Pair>& pairs_over_noise_seeds() {
    static const std::vector<Pair> pairs = [] {
        std::vector<Pair> out;
        for (std::uint64_t seed = 101; seed <= 108; ++seed) out.push_back(simulate_pair(seed));
        return out;
    }();
    return pairs;
}

/// Mean and largest error of estimates over pairs_over_noise_seeds().
inline void report_errors_over_seeds(benchmark::State& state, const std::vector<Eigen::Isometry3d>& estimates) {
    double sum_mm = 0, max_mm = 0, sum_deg = 0;
    for (std::size_t k = 0; k < estimates.size(); ++k) {
        const Eigen::Isometry3d e = pairs_over_noise_seeds()[k].truth.inverse() * estimates[k];
        const double mm = 1000 * e.translation().norm();
        sum_mm += mm, max_mm = std::max(max_mm, mm);
        sum_deg += rad_to_deg(Eigen::AngleAxisd(e.linear()).angle());
    }
    const double n = static_cast<double>(std::max<std::size_t>(1, estimates.size()));
    state.counters["mean_err_mm"] = sum_mm / n;
    state.counters["max_err_mm"] = max_mm;
    state.counters["mean_err_deg"] = sum_deg / n;
}

inline void report_error(benchmark::State& state, const Eigen::Isometry3d& estimate) {
    const Eigen::Isometry3d e = pair().truth.inverse() * estimate;
    state.counters["err_cm"] = 100 * e.translation().norm();
    state.counters["err_deg"] = rad_to_deg(Eigen::AngleAxisd(e.linear()).angle());
}

/// Ours end to end from the triangulated images (normals come from the grid with the mesh).
inline void run_ours_icp(benchmark::State& state, const IcpParams& params = {}) {
    pair();  // simulate the pair before the clock runs
    Eigen::Isometry3d estimate;
    for (auto _ : state) {
        const IcpResult r = register_icp(surfels_from_mesh(pair().target),
                                         surfels_from_mesh(pair().source), Eigen::Isometry3d::Identity(),
                                         params);
        estimate = r.T_target_source;
    }
    report_error(state, estimate);
}

/// The same with the finest level's pairs weighted by their inverse variance (as missions do).
inline void run_ours_icp_inverse_variance(benchmark::State& state) {
    IcpParams params;
    params.finest_weighting = SurfelWeighting::InverseVariance;
    run_ours_icp(state, params);
}

}  // namespace nbv::benchmarks
