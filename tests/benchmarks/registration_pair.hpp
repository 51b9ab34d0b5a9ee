#pragma once
// The registration benchmarks' pair, shared by ours and the peers: two simulated depth images in
// room A of the built-in building, 0.3 m and 10 deg apart, 1 cm range noise, triangulated and
// colored by our pipeline.
#include <benchmark/benchmark.h>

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

inline const Pair& pair() {
    static const Pair p = [] {
        const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
        const RobotDescription robot;
        auto take = [&](const Pose2& pose) {
            drivers::SimulatedRobot sim(world, pose, robot);
            return process_depth_image(sim.scanner().acquire(), sim.camera().capture(), robot).mesh;
        };
        const Pose2 a{2.0, 3.3, 0.5}, b{2.3, 3.3, 0.5 + deg_to_rad(10)};
        const Eigen::Isometry3d T_a = a.to_isometry() * robot.T_robot_scanner;
        const Eigen::Isometry3d T_b = b.to_isometry() * robot.T_robot_scanner;
        return Pair{take(a), take(b), T_a.inverse() * T_b};
    }();
    return p;
}

inline void report_error(benchmark::State& state, const Eigen::Isometry3d& estimate) {
    const Eigen::Isometry3d e = pair().truth.inverse() * estimate;
    state.counters["err_cm"] = 100 * e.translation().norm();
    state.counters["err_deg"] = rad_to_deg(Eigen::AngleAxisd(e.linear()).angle());
}

/// Ours end to end from the triangulated images (normals come from the grid with the mesh).
inline void run_ours_icp(benchmark::State& state) {
    pair();  // simulate the pair before the clock runs
    Eigen::Isometry3d estimate;
    for (auto _ : state) {
        const IcpResult r = register_icp(surfels_from_mesh(pair().target),
                                         surfels_from_mesh(pair().source), Eigen::Isometry3d::Identity());
        estimate = r.T_target_source;
    }
    report_error(state, estimate);
}

}  // namespace nbv::benchmarks
