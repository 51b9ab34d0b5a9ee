// Registration along a plain corridor, ours against PCL GICP, where exploration of Freiburg 52
// goes wrong (issue 4): a corridor image registered against the images a mission had before it,
// all simulated at their true poses, started from the truth and from the truth moved along the
// corridor's axis. A method that holds the axis stays where it started (the walls and floor say
// nothing along it); one that slides moves on its own. The counters are signed errors against the
// truth, in the map frame (the corridor runs along x).
//
// The scene: tests/support/freiburg_corridor.hpp.
#include <benchmark/benchmark.h>

#include <cmath>

#include "freiburg_corridor.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/math/angles.hpp"
#include "pcl_gicp.hpp"
#include "peer_ratios.hpp"

namespace {

using namespace nbv;

using testing::CorridorScene;
const CorridorScene& scene() { return testing::freiburg_corridor_scene(); }

/// The start: the truth moved by state.range(0) centimetres along the corridor (x).
Eigen::Isometry3d start_of(const benchmark::State& state) {
    Eigen::Isometry3d start = scene().T_map_source;
    start.translation().x() += 0.01 * static_cast<double>(state.range(0));
    return start;
}

void report(benchmark::State& state, const Eigen::Isometry3d& result) {
    const Eigen::Isometry3d& truth = scene().T_map_source;
    const Eigen::Vector3d e = result.translation() - truth.translation();
    state.counters["start_along_axis_m"] = start_of(state).translation().x() - truth.translation().x();
    state.counters["axis_error_m"] = e.x();
    state.counters["across_error_m"] = std::hypot(e.y(), e.z());
    state.counters["rotation_error_deg"] =
        rad_to_deg(Eigen::AngleAxisd(result.linear() * truth.linear().transpose()).angle());
}

void run_ours(benchmark::State& state, const IcpParams& params) {
    const CorridorScene& s = scene();
    IcpResult r;
    for (auto _ : state) r = register_icp(s.model, s.source, start_of(state), params);
    state.counters["accepted"] = r.accepted();
    state.counters["degenerate_directions"] = r.degenerate_directions;
    report(state, r.T_target_source);
}

// Ours as the mission runs it (keeping the guess along directions the pairs leave unconstrained).
void BM_CorridorAxis_Ours(benchmark::State& state) { run_ours(state, MissionParams{}.map.icp); }
BENCHMARK(BM_CorridorAxis_Ours)->Arg(0)->Arg(20)->Arg(-20)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_CorridorAxis_OursGeometryOnly(benchmark::State& state) {
    IcpParams params = MissionParams{}.map.icp;
    params.remission_residual_weight = params.finest_remission_residual_weight = 0.0;
    params.lambda_remission_m2 = 0.0;
    run_ours(state, params);
}
BENCHMARK(BM_CorridorAxis_OursGeometryOnly)->Arg(0)->Arg(20)->Arg(-20)->Unit(benchmark::kMillisecond)->Iterations(1);

// With the remission gradients that the neighbours do not support shrunk away (icp.hpp).
void BM_CorridorAxis_OursSignificantRemission(benchmark::State& state) {
    IcpParams params = MissionParams{}.map.icp;
    params.remission_gradient_min_f = 4.0;
    run_ours(state, params);
}
BENCHMARK(BM_CorridorAxis_OursSignificantRemission)->Arg(0)->Arg(20)->Arg(-20)->Unit(benchmark::kMillisecond)->Iterations(1);

// PCL GICP on 5 cm voxels (as in the other peer benchmarks), pairs within 0.3 m.
void BM_CorridorAxis_PclGicp(benchmark::State& state) {
    const CorridorScene& s = scene();
    benchmarks::GicpRun run;
    for (auto _ : state) run = benchmarks::run_pcl_gicp(s.model.points, s.source.points, start_of(state));
    state.counters["converged"] = run.converged;
    report(state, run.T_target_source);
}
BENCHMARK(BM_CorridorAxis_PclGicp)->Arg(0)->Arg(20)->Arg(-20)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
    std::vector<nbv::benchmarks::PeerComparison> comparisons;
    for (const char* start : {"0", "20", "-20"}) {
        comparisons.push_back({std::string("BM_CorridorAxis_Ours/") + start + "/iterations:1",
                               {std::string("BM_CorridorAxis_PclGicp/") + start + "/"}});
    }
    return nbv::benchmarks::run_with_peer_ratios(argc, argv, std::move(comparisons));
}
